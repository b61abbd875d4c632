#pragma once
// Checkpoint files of a training run (`propsense train --checkpoint FILE`, `--resume FILE`).
// One file holds every restart of a multi-start run: the finished ones (summary and returned
// weights), the ones in flight (the trainer's whole state, TrainerState in training.h) and the
// ones not begun, plus a fingerprint of the options and data so that a resume with anything
// different is refused by name. Doubles are written as C99 hexadecimal floats, which read back
// to the same bits (decimal text would need 17 significant digits and a correctly rounding
// reader); NaN and infinities as "nan", "inf", "-inf".
//
// Reading is hostile-input safe: bounded (ReadFileToString's limit), strict JSON, every field
// checked for type, range and size, errors as InputError "<file>: checkpoint field '<path>':
// ...". The trainer's own values are checked again by size when a trainer resumes.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "propsense/train/training.h"

namespace propsense::train {

inline constexpr int kCheckpointFormatVersion = 1;

// Exact text of a double: "0x1.91eb851eb851fp+1", "0x0p+0", "-0x0p+0", "nan", "inf", "-inf".
std::string FormatExactDouble(double v);
// Reads what FormatExactDouble writes (and plain decimal numbers); false for anything else,
// trailing characters included.
bool ParseExactDouble(std::string_view text, double* v);

enum class RestartStatus {
  kPending,   // not begun: starts afresh on resume
  kRunning,   // in flight: `state` resumes it
  kFinished,  // done: `summary` and `weights` are its result
};
std::string_view ToString(RestartStatus status);  // "pending" "running" "finished"

struct RestartCheckpoint {
  RestartStatus status = RestartStatus::kPending;
  TrainerState state;        // kRunning
  TrainingSummary summary;   // kFinished
  Vector weights;            // kFinished: the returned weights
};

// Option name -> value text, in a fixed order (TrainingFingerprint in trainer.h).
using Fingerprint = std::vector<std::pair<std::string, std::string>>;

struct TrainingCheckpoint {
  Fingerprint fingerprint;
  // Kept as is for the caller (the CLI stores its arguments here so that `--resume FILE` alone
  // can repeat them); not interpreted by the library.
  std::string command;
  std::vector<RestartCheckpoint> restarts;  // one per restart, in restart order
};

std::string CheckpointToJson(const TrainingCheckpoint& checkpoint);
// Throws InputError "<source>: ..." naming the bad field.
TrainingCheckpoint CheckpointFromJson(std::string_view text, const std::string& source);
// Atomic write (atomic_file.h). Throws RunError when the folder is not writable.
void SaveCheckpoint(const std::string& path, const TrainingCheckpoint& checkpoint);
// Bounded read, then CheckpointFromJson.
TrainingCheckpoint LoadCheckpoint(const std::string& path);
// Throws InputError naming the first option whose value differs (or is missing) between the
// checkpoint and this run: "<source>: the checkpoint was written with <name> = <a>, this run
// has <b>".
void CheckFingerprint(const Fingerprint& in_checkpoint, const Fingerprint& this_run,
                      const std::string& source);

}  // namespace propsense::train
