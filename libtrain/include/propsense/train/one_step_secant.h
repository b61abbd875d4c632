#pragma once
// One-step secant, Battiti (1992) Neural Computation 4:141-166, as MATLAB trainoss: the BFGS
// direction from an identity matrix updated once with the last step (O(n) memory).
#include "propsense/train/line_search.h"
#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

inline constexpr double kOneStepSecantMinGradient = 1e-10;

// Each epoch: one MATLAB line search with the carried LineSearchState (ch_perf = E at epoch 0)
// along d = -g + A s + B y (Battiti 1992 one-step secant, s = last step a d, y = change of
// gradient); restart to -g when rem(epoch, N) == 0, s.y == 0 or g . d > 0 (MATLAB R2012b). A
// zero step stops the run with kMinStep.
TrainingSummary MinimizeOneStepSecant(DifferentiableFunction& f, LineSearchType line_search,
                                      const LineSearchOptions& line_search_options,
                                      const StoppingCriteria& stopping, Vector* x,
                                      const TrainingHooks& hooks = {});

}  // namespace propsense::train
