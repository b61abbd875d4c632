#include "propsense/train/rprop.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "internal/evaluate.h"
#include "internal/option_check.h"
#include "propsense/train/epoch_monitor.h"
#include "propsense/train/error.h"

namespace propsense::train {

RpropOptions RpropOptions::Proben1Linear() {
  // Prechelt (1994) Proben1, TR 21/94, RPROP settings for linear networks.
  RpropOptions options;
  options.delta_increase = 1.2;
  options.delta_decrease = 0.5;
  options.delta_max = 50.0;
  options.delta_min = 0.0;
  options.delta_initial_random_low = 0.005;
  options.delta_initial_random_high = 0.02;
  options.previous_gradient_starts_as_gradient = false;  // Riedmiller & Braun's first step
  return options;
}

RpropOptions RpropOptions::Proben1Mlp() {
  // Prechelt (1994) Proben1, TR 21/94, RPROP settings for multilayer perceptrons.
  RpropOptions options = Proben1Linear();
  options.delta_increase = 1.1;
  options.delta_initial_random_low = 0.05;
  options.delta_initial_random_high = 0.2;
  return options;
}

bool RpropOptions::IsValid(std::string* error) const {
  using internal::Require;
  return Require(delta_increase > 1.0, "rprop.delta_increase", "must be > 1", delta_increase,
                 error) &&
         Require(delta_decrease > 0.0 && delta_decrease < 1.0, "rprop.delta_decrease",
                 "must be in (0, 1)", delta_decrease, error) &&
         Require(delta_min >= 0.0, "rprop.delta_min", "must be >= 0", delta_min, error) &&
         Require(delta_max > delta_min && std::isfinite(delta_max), "rprop.delta_max",
                 "must be finite and > rprop.delta_min", delta_max, error) &&
         Require(delta_initial > 0.0 && delta_initial <= delta_max, "rprop.delta_initial",
                 "must be in (0, rprop.delta_max]", delta_initial, error) &&
         Require(delta_initial_random_high == 0.0 ||
                     (delta_initial_random_low > 0.0 &&
                      delta_initial_random_low <= delta_initial_random_high &&
                      delta_initial_random_high <= delta_max),
                 "rprop.delta_initial_random_low",
                 "must satisfy 0 < low <= delta_initial_random_high <= delta_max", 
                 delta_initial_random_low, error);
}

TrainingSummary MinimizeRprop(DifferentiableFunction& f, const RpropOptions& options,
                              const StoppingCriteria& stopping, Vector* x,
                              const TrainingHooks& hooks) {
  const std::string_view name =
      options.variant == RpropVariant::kMatlab ? "trainrp" : "irprop_minus";
  std::string error;
  if (!options.IsValid(&error) || !stopping.IsValid(&error)) {
    return EpochMonitor::Invalid(name, error);
  }
  EpochMonitor monitor(name, stopping, kRpropMinGradient, 6, hooks);
  const Eigen::Index n = x->size();
  Vector delta(n);
  if (options.delta_initial_random_high > 0.0) {
    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> draw(options.delta_initial_random_low,
                                                options.delta_initial_random_high);
    for (Eigen::Index i = 0; i < n; ++i) delta[i] = draw(rng);
  } else {
    delta.setConstant(options.delta_initial);
  }
  double cost = 0.0;
  Vector gradient(n);
  Vector previous_gradient = Vector::Zero(n);
  Vector x_trial(n);
  EpochValues values;
  values.step = delta.maxCoeff();
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    gradient = state.VectorOf("gradient", n);
    previous_gradient = state.VectorOf("previous_gradient", n);
    delta = state.VectorOf("delta", n);  // the update values, random start included
    if (!(delta.minCoeff() >= options.delta_min && delta.maxCoeff() <= options.delta_max)) {
      throw InputError("checkpoint: trainer state 'delta' has update values outside [delta_min, "
                       "delta_max]");
    }
  } else {
    running = internal::StartAt(f, *x, monitor, &cost, &gradient, values);
    // MATLAB R2012b trainrp starts with gX_old = gX, so every update value is already
    // increased once before the first step; Riedmiller & Braun (1993) and iRPROP- (Igel &
    // Huesken 2000) start from 0.
    if (options.variant == RpropVariant::kMatlab && options.previous_gradient_starts_as_gradient) {
      previous_gradient = gradient;
    }
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->vectors["gradient"] = gradient;
    state->vectors["previous_gradient"] = previous_gradient;
    state->vectors["delta"] = delta;
  });
  while (running) {
    // Riedmiller & Braun (1993) update-value rule: adapt each Delta from the sign of g_prev * g.
    for (Eigen::Index i = 0; i < n; ++i) {
      const double product = previous_gradient[i] * gradient[i];
      if (product > 0.0) {
        delta[i] = std::min(delta[i] * options.delta_increase, options.delta_max);
      } else if (product < 0.0) {
        delta[i] = std::max(delta[i] * options.delta_decrease, options.delta_min);
        // iRPROP- (Igel & Huesken 2000): forget the gradient, skip this weight.
        if (options.variant == RpropVariant::kIRpropMinus) gradient[i] = 0.0;
      }
      const double sign = gradient[i] > 0.0 ? 1.0 : (gradient[i] < 0.0 ? -1.0 : 0.0);
      x_trial[i] = (*x)[i] - sign * delta[i];
    }
    previous_gradient = gradient;
    double trial_cost = 0.0;
    if (!internal::EvaluateCostAndGradient(f, x_trial, monitor, &trial_cost, &gradient)) {
      monitor.Stop(StopReason::kNonFiniteCost,
                   "Cost or gradient not finite after an Rprop step; returning the last good "
                   "iterate.");
      break;
    }
    x->swap(x_trial);
    cost = trial_cost;
    values.step = delta.maxCoeff();
    running = monitor.EndEpoch(*x, cost, gradient.norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
