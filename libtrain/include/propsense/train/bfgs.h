#pragma once
// BFGS quasi-Newton with a line search, as MATLAB R2012b trainbfg (Gill, Murray & Wright 1981
// p. 119). Keeps the dense n x n Hessian approximation and its SVD rank test: for small n only.
#include "propsense/train/line_search.h"
#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

inline constexpr double kBfgsMinGradient = 1e-6;

// Each epoch: d = -H \ g after the BFGS update H += g_old g_old^T / (g_old^T d) + y y^T / (y^T s)
// (each term only when its denominator is non-zero; H kept when the result has a NaN or is rank
// deficient; I and -g when g . d > 0), then one MATLAB line search with the carried
// LineSearchState. The first epoch, and the epoch after a step a <= tol, restart from H = I,
// d = -g and ch_perf = E. Two zero steps in a row stop the run with kMinStep.
TrainingSummary MinimizeBfgs(DifferentiableFunction& f, LineSearchType line_search,
                             const LineSearchOptions& line_search_options,
                             const StoppingCriteria& stopping, Vector* x,
                             const TrainingHooks& hooks = {});

}  // namespace propsense::train
