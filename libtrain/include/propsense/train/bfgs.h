#pragma once
// BFGS quasi-Newton with a line search, as MATLAB trainbfg (Dennis & Schnabel 1983 ch. 9).
// Keeps the dense n x n inverse-Hessian approximation: for small n only.
#include "propsense/train/line_search.h"
#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

inline constexpr double kBfgsMinGradient = 1e-6;

// Each epoch: one line search (first trial step 1) along d = -H g, then the BFGS update of the
// inverse Hessian H (skipped when s.y <= 0). H is reset to I when d is not a descent direction.
// A zero step stops the run with kMinStep.
TrainingSummary MinimizeBfgs(DifferentiableFunction& f, LineSearchType line_search,
                             const LineSearchOptions& line_search_options,
                             const StoppingCriteria& stopping, Vector* x,
                             const TrainingHooks& hooks = {});

}  // namespace propsense::train
