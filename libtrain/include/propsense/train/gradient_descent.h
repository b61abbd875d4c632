#pragma once
// Batch gradient descent: MATLAB traingd, traingdm, traingda, traingdx.
#include <string>

#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

enum class GradientDescentVariant {
  kPlain,             // traingd:  dX = -lr g
  kMomentum,          // traingdm: dX = mc dX_prev - (1 - mc) lr g
  kAdaptive,          // traingda: dX = -lr g with the lr_inc / lr_dec / max_perf_inc rules
  kAdaptiveMomentum,  // traingdx: dX = mc dX_prev - (1 - mc) lr g with the traingda rules
};

struct GradientDescentOptions {
  double learning_rate = 0.01;      // lr
  double momentum = 0.9;            // mc (gdm, gdx)
  double lr_increase = 1.05;        // lr_inc (gda, gdx)
  double lr_decrease = 0.7;         // lr_dec (gda, gdx)
  double max_perf_increase = 1.04;  // max_perf_inc (gda, gdx)
  bool IsValid(std::string* error) const;
};

// MATLAB default min_grad of the GD family and trainrp.
inline constexpr double kGradientDescentMinGradient = 1e-5;

// One gradient evaluation per epoch. For the adaptive variants an epoch whose new cost exceeds
// max_perf_increase times the old one is rejected (x kept, lr *= lr_decrease, and for traingdx
// the momentum term restarted at dX = -lr g); otherwise it is accepted and lr *= lr_increase when
// the cost fell. traingdm and traingdx start from dX = -lr g(x0) (MATLAB R2012b).
// The record's step is the learning rate used in the epoch.
TrainingSummary MinimizeGradientDescent(DifferentiableFunction& f,
                                        GradientDescentVariant variant,
                                        const GradientDescentOptions& options,
                                        const StoppingCriteria& stopping, Vector* x,
                                        const TrainingHooks& hooks = {});

}  // namespace propsense::train
