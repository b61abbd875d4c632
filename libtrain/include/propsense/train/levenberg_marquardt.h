#pragma once
// Levenberg–Marquardt (Levenberg 1944, Marquardt 1963; Hagan & Menhaj 1994) as MATLAB trainlm.
#include <string>

#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

// Which MATLAB release's trainlm/trainbr step. kR2012b (and later, the default): trainlm solves
// (J^T J / m + mu I) dx = -J^T e / m for mse (m error elements), and trainbr takes gamma from the
// J^T J of the new point without clamping; kLegacy (NNT 4, 2002, and the 2008 toolbox, kept by
// MatlabLegacy2002Options): the plain sums (J^T J + mu I) dx = -J^T e and gamma from the J^T J of
// the epoch's start.
enum class LevenbergMarquardtRelease { kR2012b, kLegacy };

struct LevenbergMarquardtOptions {  // trainlm (trainbr uses mu = 0.005)
  double mu = 0.001;
  double mu_decrease = 0.1;
  double mu_increase = 10.0;
  double mu_max = 1.0e10;
  LevenbergMarquardtRelease release = LevenbergMarquardtRelease::kR2012b;
  // The damped Cholesky through LAPACK's dpotrf/dpotrs where libtrain is built with a BLAS
  // (PROPSENSE_BLAS) and the network has at least 64 weights (below, the solve takes microseconds
  // either way and Eigen's LLT keeps the bits of builds without LAPACK); false = Eigen's LLT always. Either falls back to
  // LDL^T when the damped matrix is not positive definite.
  bool use_lapack = true;
  bool IsValid(std::string* error) const;
};

inline constexpr double kLevenbergMarquardtMinGradient = 1e-7;
// MATLAB keeps mu from underflowing after many successful steps.
inline constexpr double kLevenbergMarquardtMuFloor = 1e-20;

// Each epoch: J^T J and J^T r at x (EvaluateNormalEquations), then dx = -(J^T J / m + mu I)^{-1}
// J^T r / m (R2012b; kLegacy: without the 1/m) by Cholesky, LDL^T fallback, with mu *=
// mu_increase until the cost falls (cost-only evaluations); on success mu *= mu_decrease. An
// epoch in which mu passes mu_max counts, with the weights unchanged, and the next epoch stops
// with kMuMax (MATLAB's test mu >= mu_max at the start of each epoch). The record's gradient norm
// is |grad cost| = 2 |J^T r| / m in both forms, mu the damping after the epoch.
TrainingSummary MinimizeLevenbergMarquardt(LeastSquaresFunction& f,
                                           const LevenbergMarquardtOptions& options,
                                           const StoppingCriteria& stopping, Vector* x,
                                           const TrainingHooks& hooks = {});

}  // namespace propsense::train
