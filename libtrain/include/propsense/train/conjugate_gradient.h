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

// Each epoch: one line search along the current direction (first trial step the larger of
// delta and Fletcher's estimate 2 |dE_prev| / |E'(0)|), then the next direction. Restart to
// steepest descent every n epochs (n = number of parameters) or when the direction is not a
// descent direction; traincgb also restarts when |g_prev . g| >= 0.2 |g|^2 and normalises the
// direction (training-reference §2c). A zero step stops the run with kMinStep.
TrainingSummary MinimizeConjugateGradient(DifferentiableFunction& f,
                                          ConjugateGradientUpdate update,
                                          LineSearchType line_search,
                                          const LineSearchOptions& line_search_options,
                                          const StoppingCriteria& stopping, Vector* x,
                                          const TrainingHooks& hooks = {});

}  // namespace propsense::train
