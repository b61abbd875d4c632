// libFuzzer target: the training-checkpoint loader (`train --resume FILE`, CheckpointFromJson)
// must either load or throw InputError, never crash, hang or throw anything else; what loads
// must also serialise and load back to the same text (the writer's exact-double promise).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "propsense/train/checkpoint.h"
#include "propsense/train/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const propsense::train::TrainingCheckpoint checkpoint =
        propsense::train::CheckpointFromJson(text, "fuzz.json");
    const std::string once = propsense::train::CheckpointToJson(checkpoint);
    const std::string twice = propsense::train::CheckpointToJson(
        propsense::train::CheckpointFromJson(once, "again.json"));
    if (once != twice) std::abort();  // a round trip that changes the file
  } catch (const propsense::InputError&) {
  }
  return 0;
}
