#pragma once
// First trial step of a line search inside a trainer.
#include <algorithm>
#include <cmath>

#include "propsense/train/epoch_monitor.h"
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

// One line-search step of a trainer (CG family, BFGS, OSS): first trial step, search along
// `direction`, evaluation counts into the monitor. When no lower finite cost is found the monitor
// is stopped (kNonFiniteCost if only non-finite points were met, else kMinStep) and the result's
// step is 0; x and gradient are untouched, *x_new and *gradient_new hold the accepted point.
inline LineSearchResult SearchAlongDirection(LineSearchType type, const LineSearchOptions& options,
                                             DifferentiableFunction& f, const Vector& x,
                                             const Vector& direction, double cost,
                                             const Vector& gradient, double previous_cost_change,
                                             bool quasi_newton, EpochMonitor& monitor,
                                             Vector* x_new, Vector* gradient_new) {
  const double slope = gradient.dot(direction);
  const double first_step =
      FirstTrialStep(type, options, previous_cost_change, slope, quasi_newton);
  const LineSearchResult found = LineSearch(type, options, f, x, direction, cost, gradient,
                                            first_step, x_new, gradient_new);
  monitor.CountCostEvaluations(found.num_cost_evaluations);
  monitor.CountGradientEvaluations(found.num_gradient_evaluations);
  if (found.step == 0.0) {
    if (found.num_non_finite > 0) {
      monitor.Stop(StopReason::kNonFiniteCost,
                   "Line search met only non-finite costs; returning the last good iterate.");
    } else {
      monitor.Stop(StopReason::kMinStep);
    }
  }
  return found;
}

// The MATLAB form of SearchAlongDirection: the trainer keeps one LineSearchState for the run
// (LineSearchState::Start(options) before the first epoch) and, before calling this each epoch,
// calls state->Restart(cost) at the first epoch (and, for trainbfg, after a step a <= tol) or
// state->Advance(cost) otherwise; the search reads delta, tol and ch_perf from *state and leaves
// MATLAB's updated delta and tol there. Evaluation counts and the step-0 stop as above, unless
// stop_on_zero_step is false (the parity reference's trainbfg restarts from H = I after a step
// a <= tol instead of stopping). x_new is x + a d even when srchgol measured a from a moved
// origin (as MATLAB's trainers apply it).
inline LineSearchResult SearchAlongDirectionMatlab(LineSearchType type,
                                                   const LineSearchOptions& options,
                                                   DifferentiableFunction& f, const Vector& x,
                                                   const Vector& direction, double cost,
                                                   const Vector& gradient, LineSearchState* state,
                                                   EpochMonitor& monitor, Vector* x_new,
                                                   Vector* gradient_new,
                                                   bool stop_on_zero_step = true) {
  const LineSearchResult found =
      LineSearch(type, options, f, x, direction, cost, gradient, state, x_new, gradient_new);
  monitor.CountCostEvaluations(found.num_cost_evaluations);
  monitor.CountGradientEvaluations(found.num_gradient_evaluations);
  if (found.step == 0.0 && (stop_on_zero_step || found.num_non_finite > 0)) {
    if (found.num_non_finite > 0) {
      monitor.Stop(StopReason::kNonFiniteCost,
                   "Line search met only non-finite costs; returning the last good iterate.");
    } else {
      monitor.Stop(StopReason::kMinStep);
    }
  }
  return found;
}

}  // namespace propsense::train::internal
