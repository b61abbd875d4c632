#pragma once
// A folder replaced as a whole. Its new content is written into a sibling staging folder
// ("<target>.<pid>.staging", same parent, so the swap is two renames on one file system); entries
// of the old folder the caller will not write (Keep) are carried over as hard links, so the old
// folder itself is never touched before the swap. Commit swaps the staging folder in: the old
// folder is renamed to "<target>.<pid>.old", the staging folder renamed to the target, the old
// folder removed; SIGINT and SIGTERM are blocked for those steps, so a signal never leaves the
// target missing or half-swapped. Until Commit, every error path (the destructor) and
// SIGINT/SIGTERM (a handler that unlinks what was registered here, then chains to the handler
// installed before it) remove the staging folder and leave the old folder as it was.
// A kill -9 cannot be caught: it can leave a "<target>.<pid>.staging" folder beside the target,
// never a changed target.
#include <filesystem>
#include <string>
#include <vector>

namespace propsense::plant::internal {

class StagedDirectory {
 public:
  // Resolves a symbolic link at `target` (the folder it points to is replaced), creates the
  // parent folders if missing and an empty staging folder. Throws InputError when the target
  // exists and is not a folder, RunError when the staging folder cannot be created.
  explicit StagedDirectory(const std::string& target);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& staging() const { return staging_; }

  // Writes staging() / relative (a path inside the folder, '/'-separated, no "..") whole and
  // flushed, its parent folders created; everything created is registered for removal on a
  // signal. Throws RunError naming target() / relative when it cannot be written.
  void WriteFile(const std::string& relative, const std::string& content);

  // Carries every entry of the old folder whose path (relative to the target) was not written
  // into the staging folder: folders recreated, files and symbolic links hard-linked (copied
  // when the file system has no hard links). Call after the last WriteFile.
  void KeepOthers();

  // Swaps the staging folder in (see above). Throws RunError, with the old folder restored, when
  // a rename fails.
  void Commit();

 private:
  void Register(const std::filesystem::path& path);
  void CreateFolders(const std::filesystem::path& relative_folder);
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace propsense::plant::internal
