#pragma once
// Conjugate gradient with a line search: MATLAB traincgf (Fletcher & Reeves 1964), traincgp
// (Polak & Ribiere 1969) and traincgb (Powell 1977 restarts of Beale's 1972 three-term method).
#include "propsense/train/line_search.h"
#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

enum class ConjugateGradientUpdate { kFletcherReeves, kPolakRibiere, kPowellBeale };

// MATLAB default min_grad of traincgf/p/b (and trainoss).
inline constexpr double kConjugateGradientMinGradient = 1e-10;

// MATLAB R2012b traincgf/p/b (training-reference §2c). Each epoch: the next direction from the
// unnormalised previous one, normalised to unit length, then one MATLAB line search along it
// with the carried LineSearchState (first trial max(delta, |2 ch_perf / E'(0)|), ch_perf = E at
// epoch 0 and the last epoch's cost change after). traincgf/p restart to steepest descent when
// rem(epoch, N) == 0 (N = number of parameters); traincgb restarts Powell's pair when
// |g_prev . g| >= 0.2 |g|^2 or N epochs after the last; all restart when g . d >= -0.001 |g|.
// line_search_options.matlab_release = kNnt4 gives NNT 4's srchcha. A zero step stops the run
// with kMinStep.
TrainingSummary MinimizeConjugateGradient(DifferentiableFunction& f,
                                          ConjugateGradientUpdate update,
                                          LineSearchType line_search,
                                          const LineSearchOptions& line_search_options,
                                          const StoppingCriteria& stopping, Vector* x,
                                          const TrainingHooks& hooks = {});

}  // namespace propsense::train
