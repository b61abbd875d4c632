#pragma once
// One line-search step inside a trainer (MATLAB's carried delta, tol and ch_perf).
#include <algorithm>
#include <cmath>
#include <limits>

#include "propsense/train/epoch_monitor.h"
#include "propsense/train/line_search.h"

namespace propsense::train::internal {

// One line-search step of a trainer (CG family, BFGS, OSS) in MATLAB's form: the trainer keeps
// one LineSearchState for the run (LineSearchState::Start(options) before the first epoch) and,
// before calling this each epoch, calls state->Restart(cost) at the first epoch (and, for
// trainbfg, after a step a <= tol) or state->Advance(cost) otherwise; the search reads delta, tol
// and ch_perf from *state and leaves MATLAB's updated delta and tol there. Evaluations are
// counted into the monitor. When no lower finite cost is found the result's step is 0 and the
// monitor is stopped (kNonFiniteCost if only non-finite points were met, else kMinStep; the
// latter not when stop_on_zero_step is false: trainbfg restarts from H = I after a step
// a <= tol instead). x_new is x + a d even when srchgol measured a from a moved origin (as
// MATLAB's trainers apply it).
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

// The line search's carried values in a checkpoint (the same keys for traincg*, trainbfg and
// trainoss); LoadSearchState range-checks what a hostile file could make harmful.
inline void SaveSearchState(const LineSearchState& search, TrainerState* state) {
  state->scalars["search_delta"] = search.delta;
  state->scalars["search_tolerance"] = search.tolerance;
  state->scalars["search_cost_change"] = search.cost_change;
  state->scalars["search_previous_cost"] = search.previous_cost;
}
inline LineSearchState LoadSearchState(const TrainerState& state) {
  LineSearchState search;
  search.delta = state.Scalar("search_delta", 0.0, std::numeric_limits<double>::max());
  search.tolerance = state.Scalar("search_tolerance", 0.0, std::numeric_limits<double>::max());
  search.cost_change = state.Scalar("search_cost_change");
  search.previous_cost = state.Scalar("search_previous_cost");
  return search;
}

}  // namespace propsense::train::internal
