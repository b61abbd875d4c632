#pragma once
// First trial step of a line search inside a trainer.
#include <algorithm>
#include <cmath>

#include "propsense/train/line_search.h"

namespace propsense::train::internal {

// Fletcher (1987, Practical Methods of Optimization, ch. 2) initial-step estimate a = 2 dE_prev / E'(0)
// from the previous epoch's cost change, never below delta (MATLAB's CG family). Quasi-Newton
// directions (BFGS, OSS) with srchbac start from the full step a = 1 (Dennis & Schnabel 1983
// ch. 6).
inline double FirstTrialStep(LineSearchType type, const LineSearchOptions& options,
                             double previous_cost_change, double slope, bool quasi_newton) {
  if (quasi_newton && type == LineSearchType::kBacktracking) return 1.0;
  double step = options.delta;
  if (previous_cost_change != 0.0 && slope < 0.0 && std::isfinite(previous_cost_change)) {
    step = std::max(step, std::abs(2.0 * previous_cost_change / slope));
  }
  return step;
}

}  // namespace propsense::train::internal
