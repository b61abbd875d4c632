#pragma once
// A one-line training progress display (epoch, performance, validation performance, ETA),
// redrawn in place with '\r' at most every `min_interval_s`. Disabled (prints nothing) when not
// attached to a terminal or when the user asked for quiet output; the caller decides that.
#include <chrono>
#include <ostream>
#include <string>

#include "propsense/train/training.h"

namespace propsense::train {

// "restart 2/5  epoch 120/1000  perf 1.234e-03  val 2.345e-03  ETA 12 s" (restart part only
// when restarts > 1; ETA assumes the run goes to max_epochs, so it is an upper bound).
std::string FormatProgress(int restart, int restarts, int max_epochs, const EpochRecord& record);

class ProgressLine {
 public:
  ProgressLine(std::ostream* out, bool enabled, int max_epochs, int restarts,
               double min_interval_s = 0.1);
  // Redraws the line if enough time has passed (always for epoch 0). Returns true (keep going),
  // so it can serve directly as an epoch hook.
  bool Update(int restart, const EpochRecord& record);
  // Ends the line (newline) if anything was drawn.
  void Finish();
  bool enabled() const { return enabled_; }

 private:
  std::ostream* out_;
  bool enabled_;
  int max_epochs_;
  int restarts_;
  double min_interval_s_;
  bool drawn_ = false;
  std::size_t last_width_ = 0;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace propsense::train
