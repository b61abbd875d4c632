// libFuzzer target: the CSV reader must either parse or throw InputError, never crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "propsense/train/csv.h"
#include "propsense/train/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const propsense::train::Table table = propsense::train::ParseCsv(text, "fuzz.csv");
    (void)propsense::train::FormatCsv(table);
  } catch (const propsense::InputError&) {
  }
  return 0;
}
