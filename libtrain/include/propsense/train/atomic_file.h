#pragma once
// Whole-file writes that never leave a half-written file behind: the content goes to a
// temporary file in the same folder, is flushed, and is renamed over the target.
#include <string>
#include <string_view>

namespace propsense {

// Throws RunError naming the path when the folder is not writable or the rename fails.
void WriteFileAtomically(const std::string& path, std::string_view content);
// Reads a whole file; throws InputError naming the path when it cannot be opened.
std::string ReadFileToString(const std::string& path);

}  // namespace propsense
