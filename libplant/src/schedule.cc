#include "propsense/plant/schedule.h"

#include <cmath>

namespace propsense::plant {

bool PiecewiseLinear::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (x.empty()) return fail("x: needs at least one point");
  if (x.size() != y.size()) return fail("y: must have as many points as x");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return fail("x[" + std::to_string(i) + "]: not finite");
    if (!std::isfinite(y[i])) return fail("y[" + std::to_string(i) + "]: not finite");
    if (i > 0 && !(x[i] > x[i - 1])) {
      return fail("x[" + std::to_string(i) + "]: must be greater than the previous point");
    }
  }
  return true;
}

double PiecewiseLinear::Evaluate(double at) const {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  std::size_t hi = 1;
  while (x[hi] < at) ++hi;
  const double fraction = (at - x[hi - 1]) / (x[hi] - x[hi - 1]);
  return y[hi - 1] + fraction * (y[hi] - y[hi - 1]);
}

bool TimeProfile::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!std::isfinite(initial_value)) return fail("initial_value: not finite");
  double previous_end = -INFINITY;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const ProfileEvent& e = events[i];
    const std::string at = "events[" + std::to_string(i) + "].";
    if (!std::isfinite(e.time_s) || e.time_s < 0.0) return fail(at + "time_s: must be >= 0");
    if (!std::isfinite(e.value)) return fail(at + "value: not finite");
    if (!std::isfinite(e.ramp_s) || e.ramp_s < 0.0) return fail(at + "ramp_s: must be >= 0");
    if (e.time_s < previous_end) {
      return fail(at + "time_s: starts before the previous event has ended");
    }
    previous_end = e.time_s + e.ramp_s;
  }
  return true;
}

double TimeProfile::Evaluate(double time_s) const {
  double value = initial_value;
  for (const ProfileEvent& e : events) {
    if (time_s < e.time_s) break;
    if (e.ramp_s > 0.0 && time_s < e.time_s + e.ramp_s) {
      return value + (e.value - value) * (time_s - e.time_s) / e.ramp_s;
    }
    value = e.value;
  }
  return value;
}

}  // namespace propsense::plant
