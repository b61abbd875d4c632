#pragma once
// Scaled conjugate gradient, Moller (1993) Neural Networks 6:525-533, as MATLAB trainscg
// (training-reference §2d): no line search; a Levenberg–Marquardt scale lambda keeps the
// curvature estimate positive.
#include <string>

#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

struct ScaledConjugateGradientOptions {  // trainscg, Moller 1993
  double sigma = 5.0e-5;   // finite-difference step scale, 0 < sigma <= 1e-4 (paper)
  double lambda = 5.0e-7;  // initial scale, 0 < lambda <= 1e-6 (paper)
  // MATLAB's page lists mu = 0.005 for trainscg; its code does not use it. Accepted and ignored.
  double mu = 0.005;
  bool IsValid(std::string* error) const;
};

inline constexpr double kScaledConjugateGradientMinGradient = 1e-6;

// Each epoch is one pass of Moller's steps 2-8 (successful or not): at most 2 gradient
// evaluations and 1 cost evaluation. The record's step is alpha, lambda the scale after the
// epoch. After a successful step of (0-based) epoch e, p = r when rem(e, N) == 0 (MATLAB R2012b:
// the first successful step is followed by steepest descent, then every N epochs).
TrainingSummary MinimizeScaledConjugateGradient(DifferentiableFunction& f,
                                                const ScaledConjugateGradientOptions& options,
                                                const StoppingCriteria& stopping, Vector* x,
                                                const TrainingHooks& hooks = {});

}  // namespace propsense::train
