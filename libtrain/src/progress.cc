#include "propsense/train/progress.h"

#include <cmath>
#include <cstdio>

namespace propsense::train {

std::string FormatProgress(int restart, int restarts, int max_epochs, const EpochRecord& record) {
  char buffer[256];
  std::string line;
  if (restarts > 1) {
    std::snprintf(buffer, sizeof buffer, "restart %d/%d  ", restart + 1, restarts);
    line += buffer;
  }
  std::snprintf(buffer, sizeof buffer, "epoch %d/%d  perf %.3e", record.epoch, max_epochs,
                record.cost);
  line += buffer;
  if (!std::isnan(record.validation_cost)) {
    std::snprintf(buffer, sizeof buffer, "  val %.3e (fail %d)", record.validation_cost,
                  record.validation_failures);
    line += buffer;
  }
  if (record.epoch > 0 && max_epochs > record.epoch) {
    const double eta = record.time_s / record.epoch * (max_epochs - record.epoch);
    std::snprintf(buffer, sizeof buffer, "  ETA <= %.0f s", eta);
    line += buffer;
  }
  return line;
}

ProgressLine::ProgressLine(std::ostream* out, bool enabled, int max_epochs, int restarts,
                           double min_interval_s)
    : out_(out),
      enabled_(enabled && out != nullptr),
      max_epochs_(max_epochs),
      restarts_(restarts),
      min_interval_s_(min_interval_s) {}

bool ProgressLine::Update(int restart, const EpochRecord& record) {
  if (!enabled_) return true;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && record.epoch != 0 &&
      std::chrono::duration<double>(now - last_draw_).count() < min_interval_s_) {
    return true;
  }
  std::string line = FormatProgress(restart, restarts_, max_epochs_, record);
  const std::size_t width = line.size();
  if (width < last_width_) line.append(last_width_ - width, ' ');
  *out_ << '\r' << line << std::flush;
  last_width_ = width;
  drawn_ = true;
  last_draw_ = now;
  return true;
}

void ProgressLine::Finish() {
  if (enabled_ && drawn_) *out_ << '\n' << std::flush;
  drawn_ = false;
}

}  // namespace propsense::train
