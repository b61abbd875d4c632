#include "propsense/train/scaled_conjugate_gradient.h"

#include <cmath>
#include <limits>

#include "internal/evaluate.h"
#include "internal/option_check.h"
#include "propsense/train/epoch_monitor.h"

namespace propsense::train {

bool ScaledConjugateGradientOptions::IsValid(std::string* error) const {
  using internal::Require;
  // Moller (1993): 0 < sigma <= 1e-4 and 0 < lambda_1 <= 1e-6 are the suggested ranges;
  // larger values are allowed but must be positive and finite.
  return Require(sigma > 0.0 && std::isfinite(sigma), "scg.sigma", "must be > 0", sigma,
                 error) &&
         Require(lambda > 0.0 && std::isfinite(lambda), "scg.lambda", "must be > 0", lambda,
                 error) &&
         Require(mu >= 0.0, "scg.mu", "must be >= 0", mu, error);
}

TrainingSummary MinimizeScaledConjugateGradient(DifferentiableFunction& f,
                                                const ScaledConjugateGradientOptions& options,
                                                const StoppingCriteria& stopping, Vector* x,
                                                const TrainingHooks& hooks) {
  constexpr std::string_view kName = "trainscg";
  std::string error;
  if (!options.IsValid(&error) || !stopping.IsValid(&error)) {
    return EpochMonitor::Invalid(kName, error);
  }
  EpochMonitor monitor(kName, stopping, kScaledConjugateGradientMinGradient, 6, hooks);
  const Eigen::Index n = x->size();
  double cost = 0.0;
  Vector gradient(n);
  Vector x_trial(n);
  Vector gradient_trial(n);
  Vector s(n);
  EpochValues values;
  values.lambda = options.lambda;
  Vector r(n), p(n);
  double p_squared = 0.0;
  double lambda = options.lambda;
  double lambda_bar = 0.0;
  bool success = true;
  double delta = 0.0;
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    gradient = state.VectorOf("gradient", n);
    r = state.VectorOf("r", n);
    p = state.VectorOf("p", n);
    p_squared = state.Scalar("p_squared", 0.0, std::numeric_limits<double>::max());
    lambda = state.Scalar("lambda", std::numeric_limits<double>::min(), std::numeric_limits<double>::max());  // Moller's lambda stays > 0
    lambda_bar = state.Scalar("lambda_bar", 0.0, std::numeric_limits<double>::max());
    success = state.Scalar("success") != 0.0;
    delta = state.Scalar("delta");
  } else {
    running = internal::StartAt(f, *x, monitor, &cost, &gradient, values);
    // Step 1 (Moller 1993 §2 / training-reference §2d): r = -grad E, p = r.
    r = -gradient;
    p = r;
    p_squared = p.squaredNorm();
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->vectors["gradient"] = gradient;
    state->vectors["r"] = r;
    state->vectors["p"] = p;
    state->scalars["p_squared"] = p_squared;
    state->scalars["lambda"] = lambda;
    state->scalars["lambda_bar"] = lambda_bar;
    state->scalars["success"] = success ? 1.0 : 0.0;
    state->scalars["delta"] = delta;
  });
  while (running) {
    // Step 2: second-order information along p when the last step succeeded.
    if (success) {
      const double sigma_k = options.sigma / std::sqrt(p_squared);  // sigma_k = sigma / |p|
      x_trial.noalias() = *x + sigma_k * p;
      double unused = 0.0;
      if (!internal::EvaluateCostAndGradient(f, x_trial, monitor, &unused, &gradient_trial)) {
        monitor.Stop(StopReason::kNonFiniteCost,
                     "Gradient not finite at the curvature probe; returning the last good "
                     "iterate.");
        break;
      }
      s = (gradient_trial - gradient) / sigma_k;  // s = (E'(w + sigma_k p) - E'(w)) / sigma_k
      delta = p.dot(s);                           // delta = p^T s
    }
    // Step 3: scale.
    delta += (lambda - lambda_bar) * p_squared;
    // Step 4: make the Hessian estimate positive definite.
    if (delta <= 0.0) {
      lambda_bar = 2.0 * (lambda - delta / p_squared);
      delta = -delta + lambda * p_squared;
      lambda = lambda_bar;
    }
    // Step 5: step size.
    const double mu = p.dot(r);
    const double alpha = mu / delta;
    // Step 6: comparison parameter Delta = 2 delta (E(w) - E(w + alpha p)) / mu^2.
    x_trial.noalias() = *x + alpha * p;
    double trial_cost = 0.0;
    const bool trial_ok = internal::EvaluateCost(f, x_trial, monitor, &trial_cost);
    // A non-finite trial cost counts as a failed step (Delta = -1).
    if (monitor.stopped()) break;  // too many non-finite trials in a row
    double comparison = trial_ok ? 2.0 * delta * (cost - trial_cost) / (mu * mu) : -1.0;
    if (!std::isfinite(comparison)) comparison = -1.0;
    // Step 7: successful reduction?
    if (comparison >= 0.0) {
      double new_cost = 0.0;
      if (!internal::EvaluateCostAndGradient(f, x_trial, monitor, &new_cost, &gradient_trial)) {
        monitor.Stop(StopReason::kNonFiniteCost,
                     "Gradient not finite after an SCG step; returning the last good iterate.");
        break;
      }
      x->swap(x_trial);
      gradient.swap(gradient_trial);
      cost = new_cost;
      const double r_new_dot_r_old = -gradient.dot(r);
      r = -gradient;
      lambda_bar = 0.0;
      success = true;
      // Restart every N epochs, else Moller's beta. MATLAB R2012b trainscg tests rem(epoch, N)
      // == 0 on the 0-based epoch of this step, so the direction after the first successful
      // step is already steepest descent.
      if (monitor.epoch() % n == 0) {
        p = r;
      } else {
        const double beta = (r.squaredNorm() - r_new_dot_r_old) / mu;
        p = r + beta * p;
      }
      p_squared = p.squaredNorm();
      if (comparison >= 0.75) lambda *= 0.25;
    } else {
      lambda_bar = lambda;
      success = false;
    }
    // Step 8: increase the scale when the quadratic model was poor (MATLAB skips it when the new
    // direction is zero, which would divide by |p|^2 = 0).
    if (comparison < 0.25 && p_squared != 0.0) lambda += delta * (1.0 - comparison) / p_squared;
    values.step = alpha;
    values.lambda = lambda;
    running = monitor.EndEpoch(*x, cost, gradient.norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
