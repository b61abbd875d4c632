#pragma once
// Bayesian regularisation, MacKay (1992) Neural Computation 4:415-447, in the Gauss–Newton
// form of Foresee & Hagan (1997) Proc. ICNN: Levenberg–Marquardt on F = beta E_D + alpha E_W,
// E_D = sum of squared residuals, E_W = sum of squared weights, as MATLAB trainbr.
#include <string>

#include "propsense/train/levenberg_marquardt.h"
#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

struct BayesianRegularizationOptions {
  double mu = 0.005;
  double mu_decrease = 0.1;
  double mu_increase = 10.0;
  double mu_max = 1.0e10;
  // kR2012b: gamma from the J^T J of the new point, unclamped; kLegacy: from the epoch's start.
  LevenbergMarquardtRelease release = LevenbergMarquardtRelease::kR2012b;
  // The damped solve and the trace of its inverse through LAPACK as trainlm's (see
  // LevenbergMarquardtOptions::use_lapack).
  bool use_lapack = true;
  bool IsValid(std::string* error) const;
};

inline constexpr double kBayesianRegularizationMinGradient = 1e-7;

// Each epoch: one LM step on F (as trainlm, with J^T J -> beta J^T J + alpha I and
// J^T r -> beta J^T r + alpha x), then gamma = n - alpha tr((beta J^T J + alpha I)^{-1}),
// alpha = gamma / (2 E_W), beta = (m - gamma) / (2 E_D) (Foresee & Hagan 1997; J^T J of the
// new point as MATLAB R2012b, of the epoch's start with kLegacy as NNT 4 and 2008). Starts from gamma = n. The cost reported
// is f's cost (E_D / m): E_D at trial points is taken as m * cost, so f must not fold a
// regulariser into its cost. Validation stopping is off by default (max_fail 0). gamma and E_W
// are in the record and the summary.
TrainingSummary MinimizeBayesianRegularization(LeastSquaresFunction& f,
                                               const BayesianRegularizationOptions& options,
                                               const StoppingCriteria& stopping, Vector* x,
                                               const TrainingHooks& hooks = {});

}  // namespace propsense::train
