#include "propsense/train/gradient_descent.h"

#include <cmath>
#include <limits>

#include "internal/evaluate.h"
#include "internal/option_check.h"
#include "propsense/train/epoch_monitor.h"

namespace propsense::train {
namespace {

std::string_view Name(GradientDescentVariant variant) {
  switch (variant) {
    case GradientDescentVariant::kPlain: return "traingd";
    case GradientDescentVariant::kMomentum: return "traingdm";
    case GradientDescentVariant::kAdaptive: return "traingda";
    case GradientDescentVariant::kAdaptiveMomentum: return "traingdx";
  }
  return "traingd";
}

}  // namespace

bool GradientDescentOptions::IsValid(std::string* error) const {
  using internal::Require;
  return Require(learning_rate > 0.0 && std::isfinite(learning_rate),
                 "gradient_descent.learning_rate", "must be > 0", learning_rate, error) &&
         Require(momentum >= 0.0 && momentum <= 1.0, "gradient_descent.momentum",
                 "must be in [0, 1]", momentum, error) &&
         Require(lr_increase >= 1.0, "gradient_descent.lr_increase", "must be >= 1",
                 lr_increase, error) &&
         Require(lr_decrease > 0.0 && lr_decrease < 1.0, "gradient_descent.lr_decrease",
                 "must be in (0, 1)", lr_decrease, error) &&
         Require(max_perf_increase >= 1.0, "gradient_descent.max_perf_increase",
                 "must be >= 1", max_perf_increase, error);
}

TrainingSummary MinimizeGradientDescent(DifferentiableFunction& f,
                                        GradientDescentVariant variant,
                                        const GradientDescentOptions& options,
                                        const StoppingCriteria& stopping, Vector* x,
                                        const TrainingHooks& hooks) {
  const std::string_view name = Name(variant);
  std::string error;
  if (!options.IsValid(&error) || !stopping.IsValid(&error)) {
    return EpochMonitor::Invalid(name, error);
  }
  EpochMonitor monitor(name, stopping, kGradientDescentMinGradient, 6, hooks);
  const bool adaptive = variant == GradientDescentVariant::kAdaptive ||
                        variant == GradientDescentVariant::kAdaptiveMomentum;
  double lr = options.learning_rate;
  const double mc = options.momentum;
  double cost = 0.0;
  Vector gradient(x->size());
  Vector step = Vector::Zero(x->size());
  Vector x_trial(x->size());
  Vector gradient_trial(x->size());
  EpochValues values;
  values.step = lr;
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    gradient = state.VectorOf("gradient", x->size());
    step = state.VectorOf("step", x->size());  // momentum's previous change
    lr = state.Scalar("learning_rate", std::numeric_limits<double>::min(), std::numeric_limits<double>::max());        // traingda/traingdx adapt it
  } else {
    running = internal::StartAt(f, *x, monitor, &cost, &gradient, values);
    // MATLAB R2012b traingdm/traingdx start their momentum term at dX = -lr g(x0), so the first
    // step is -lr g (not -(1 - mc) lr g).
    if (variant == GradientDescentVariant::kMomentum ||
        variant == GradientDescentVariant::kAdaptiveMomentum) {
      step.noalias() = -lr * gradient;
    }
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->vectors["gradient"] = gradient;
    state->vectors["step"] = step;
    state->scalars["learning_rate"] = lr;
  });
  while (running) {
    const double lr_used = lr;
    switch (variant) {
      case GradientDescentVariant::kPlain:
      case GradientDescentVariant::kAdaptive:
        step.noalias() = -lr * gradient;  // traingd/traingda: dX = lr dperf/dX
        break;
      case GradientDescentVariant::kMomentum:
      case GradientDescentVariant::kAdaptiveMomentum:
        // traingdm and traingdx (MATLAB R2012b code; the traingdx page's "lr mc" is not what
        // it computes): dX = mc dXprev + (1 - mc) lr (-dperf/dX).
        step = mc * step - (1.0 - mc) * lr * gradient;
        break;
    }
    x_trial.noalias() = *x + step;
    double trial_cost = 0.0;
    const bool ok = internal::EvaluateCostAndGradient(f, x_trial, monitor, &trial_cost,
                                                      &gradient_trial);
    if (adaptive) {
      // traingda/traingdx: reject when the cost grows by more than max_perf_inc.
      if (!ok || trial_cost / cost > options.max_perf_increase) {
        lr *= options.lr_decrease;
        // MATLAB R2012b traingdx restarts the momentum term at dX = -lr_new g after a
        // rejection (traingda recomputes its step anyway).
        step.noalias() = -lr * gradient;
        if (monitor.stopped()) break;  // too many non-finite trials in a row
      } else {
        if (trial_cost < cost) lr *= options.lr_increase;
        x->swap(x_trial);
        gradient.swap(gradient_trial);
        cost = trial_cost;
      }
    } else {
      if (!ok) {
        monitor.Stop(StopReason::kNonFiniteCost,
                     "Cost or gradient not finite after a gradient step; returning the last "
                     "good iterate.");
        break;
      }
      x->swap(x_trial);
      gradient.swap(gradient_trial);
      cost = trial_cost;
    }
    values.step = lr_used;
    running = monitor.EndEpoch(*x, cost, gradient.norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
