#pragma once
// Piecewise-linear curves of one variable (combinator curves, torque-limit curve) and time
// profiles built from steps and ramps (handle, speed demand, external force).
#include <string>
#include <vector>

namespace propsense::plant {

// y(x) by linear interpolation between breakpoints; constant beyond the ends.
struct PiecewiseLinear {
  std::vector<double> x;  // strictly increasing
  std::vector<double> y;  // same length as x, at least one point
  bool IsValid(std::string* error) const;
  double Evaluate(double at) const;
};

// One change of a time profile: from time_s the value moves linearly from the value it had
// at time_s to `value` over ramp_s seconds (ramp_s == 0: a step).
struct ProfileEvent {
  double time_s = 0.0;
  double value = 0.0;
  double ramp_s = 0.0;
};

// value(t): initial_value until the first event, then each event in turn. Events sorted by
// time and not overlapping (an event starts after the previous ramp has ended).
struct TimeProfile {
  double initial_value = 0.0;
  std::vector<ProfileEvent> events;
  bool IsValid(std::string* error) const;
  double Evaluate(double time_s) const;
};

}  // namespace propsense::plant
