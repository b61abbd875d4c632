#pragma once
// Levenberg–Marquardt (Levenberg 1944, Marquardt 1963; Hagan & Menhaj 1994) as MATLAB trainlm.
#include <string>

#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

struct LevenbergMarquardtOptions {  // trainlm (trainbr uses mu = 0.005)
  double mu = 0.001;
  double mu_decrease = 0.1;
  double mu_increase = 10.0;
  double mu_max = 1.0e10;
  bool IsValid(std::string* error) const;
};

inline constexpr double kLevenbergMarquardtMinGradient = 1e-7;
// MATLAB keeps mu from underflowing after many successful steps.
inline constexpr double kLevenbergMarquardtMuFloor = 1e-20;

// Each epoch: J^T J and J^T r at x (EvaluateNormalEquations), then dx = -(J^T J + mu I)^{-1}
// J^T r (Cholesky, LDL^T fallback) with mu *= mu_increase until the cost falls (cost-only
// evaluations); on success mu *= mu_decrease. Stops with kMuMax when mu exceeds mu_max. The
// record's gradient norm is |grad cost| = 2 |J^T r| / m, mu the damping after the epoch.
TrainingSummary MinimizeLevenbergMarquardt(LeastSquaresFunction& f,
                                           const LevenbergMarquardtOptions& options,
                                           const StoppingCriteria& stopping, Vector* x,
                                           const TrainingHooks& hooks = {});

}  // namespace propsense::train
