#include "propsense/train/bayesian_regularization.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "internal/damped_solve.h"
#include "internal/evaluate.h"
#include "internal/option_check.h"
#include "propsense/train/epoch_monitor.h"

namespace propsense::train {

bool BayesianRegularizationOptions::IsValid(std::string* error) const {
  using internal::Require;
  return Require(mu > 0.0 && std::isfinite(mu), "bayesian_regularization.mu", "must be > 0",
                 mu, error) &&
         Require(mu_decrease > 0.0 && mu_decrease < 1.0, "bayesian_regularization.mu_decrease",
                 "must be in (0, 1)", mu_decrease, error) &&
         Require(mu_increase > 1.0 && std::isfinite(mu_increase),
                 "bayesian_regularization.mu_increase", "must be > 1", mu_increase, error) &&
         Require(mu_max > mu, "bayesian_regularization.mu_max",
                 "must be > bayesian_regularization.mu", mu_max, error);
}

TrainingSummary MinimizeBayesianRegularization(LeastSquaresFunction& f,
                                               const BayesianRegularizationOptions& options,
                                               const StoppingCriteria& stopping, Vector* x,
                                               const TrainingHooks& hooks) {
  constexpr std::string_view kName = "trainbr";
  std::string error;
  if (!options.IsValid(&error) || !stopping.IsValid(&error)) {
    return EpochMonitor::Invalid(kName, error);
  }
  const Eigen::Index m = f.num_residuals();
  const Eigen::Index n = x->size();
  if (m <= 0) return EpochMonitor::Invalid(kName, "f.num_residuals() must be > 0");
  EpochMonitor monitor(kName, stopping, kBayesianRegularizationMinGradient, 0, hooks);
  const double num_errors = static_cast<double>(m);
  const double num_parameters = static_cast<double>(n);
  internal::DampedSolver solver(n, options.use_lapack);
  Vector jt_r(n), rhs(n), step(n), x_trial(n);
  Matrix jt_j(n, n);
  double sse = 0.0;  // E_D
  const auto normal_equations = [&](const Vector& at) {
    monitor.CountGradientEvaluations();
    return f.EvaluateNormalEquations(at, &sse, &jt_r, &jt_j) && std::isfinite(sse) &&
           jt_r.allFinite() && jt_j.allFinite();
  };
  double ssw = x->squaredNorm();  // E_W
  double gamma = num_parameters;  // MATLAB trainbr starts from gamma = N
  double alpha = 0.0, beta = 0.0;
  // Foresee & Hagan (1997), hyperparameter re-estimation: alpha = gamma / (2 E_W), beta = (m - gamma) / (2 E_D).
  const auto update_hyperparameters = [&] {
    alpha = ssw == 0.0 ? 1.0 : gamma / (2.0 * ssw);
    beta = sse == 0.0 ? 1.0 : (num_errors - gamma) / (2.0 * sse);
    if (!(beta > 0.0)) beta = 1.0;
    if (!(alpha > 0.0)) alpha = 1.0;
  };
  // |grad| of the regularised mean cost (E_D + (alpha / beta) E_W) / m.
  const auto gradient_norm = [&] {
    rhs = jt_r + (alpha / beta) * *x;
    return 2.0 * rhs.norm() / num_errors;
  };
  double mu = options.mu;
  EpochValues values;
  values.mu = mu;
  bool running;
  double objective = 0.0;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    mu = state.Scalar("mu", std::numeric_limits<double>::min(), std::numeric_limits<double>::max());  // > 0, else the mu loop would not end
    sse = state.Scalar("sse");
    ssw = state.Scalar("ssw");
    // gamma is in [0, N] in exact arithmetic; R2012b does not clamp it, so rounding may put it a
    // hair outside what this run wrote: the check refuses only values no run could produce.
    gamma = state.Scalar("gamma", -num_parameters, 2.0 * num_parameters);
    alpha = state.Scalar("alpha");
    beta = state.Scalar("beta");
    objective = state.Scalar("objective");
    jt_r = state.VectorOf("jt_r", n);
    jt_j = state.MatrixOf("jt_j", n, n);
  } else {
    if (!normal_equations(*x)) {
      monitor.Start(*x, std::numeric_limits<double>::quiet_NaN(), 0.0, values);
      running = false;
    } else {
      update_hyperparameters();
      values.effective_parameters = gamma;
      values.sum_squared_weights = ssw;
      running = monitor.Start(*x, sse / num_errors, gradient_norm(), values);
    }
    objective = beta * sse + alpha * ssw;  // F = beta E_D + alpha E_W
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["mu"] = mu;
    state->scalars["sse"] = sse;
    state->scalars["ssw"] = ssw;
    state->scalars["gamma"] = gamma;
    state->scalars["alpha"] = alpha;
    state->scalars["beta"] = beta;
    state->scalars["objective"] = objective;
    state->vectors["jt_r"] = jt_r;
    state->matrices["jt_j"] = jt_j;
  });
  while (running) {
    // MATLAB trainbr, as trainlm, stops at the start of an epoch when mu >= mu_max.
    if (mu >= options.mu_max) {
      monitor.Stop(StopReason::kMuMax);
      break;
    }
    bool accepted = false;
    double trial_ssw = 0.0, trial_objective = 0.0;
    rhs = beta * jt_r + alpha * *x;  // grad F / 2
    while (mu <= options.mu_max) {
      // (beta J^T J + (mu + alpha) I) dx = -(beta J^T r + alpha x)   (Foresee & Hagan 1997)
      if (solver.Solve(jt_j, beta, mu + alpha, rhs, &step)) {
        x_trial.noalias() = *x + step;
        double trial_cost = 0.0;
        if (internal::EvaluateCost(f, x_trial, monitor, &trial_cost)) {
          trial_ssw = x_trial.squaredNorm();
          trial_objective = beta * trial_cost * num_errors + alpha * trial_ssw;
          if (trial_objective < objective) {
            accepted = true;
            mu = std::max(mu * options.mu_decrease, kLevenbergMarquardtMuFloor);
            break;
          }
        }
      }
      mu *= options.mu_increase;
      if (monitor.stopped() || monitor.TimeExceeded()) break;
    }
    if (!accepted) {
      if (monitor.stopped()) break;  // time or non-finite trials
      // The epoch in which mu passed mu_max counts, weights, gamma, alpha and beta unchanged
      // (MATLAB trainbr updates them only while mu <= mu_max); the stop comes from the mu test
      // at the start of the next epoch.
      values.mu = mu;
      values.step = 0.0;
      running = monitor.EndEpoch(*x, sse / num_errors, gradient_norm(), values);
      continue;
    }
    // gamma = N - alpha tr((beta J^T J + alpha I)^{-1}) (MacKay 1992, effective number of
    // parameters, with the Gauss–Newton Hessian of Foresee & Hagan 1997). kLegacy (NNT 4, 2008)
    // takes J^T J from the start of the epoch and this code kept gamma in [0, N]; R2012b
    // re-evaluates the Jacobian at the new point first and does not clamp.
    const bool legacy = options.release == LevenbergMarquardtRelease::kLegacy;
    if (legacy) {
      const double trace = solver.TraceOfDampedInverse(jt_j, beta, alpha);
      if (std::isfinite(trace)) {
        gamma = std::clamp(num_parameters - alpha * trace, 0.0, num_parameters);
      }
    }
    x->swap(x_trial);
    if (!normal_equations(*x)) {
      monitor.Stop(StopReason::kNonFiniteCost,
                   "Jacobian not finite after a trainbr step; returning the last good iterate.");
      break;
    }
    if (!legacy) {
      const double trace = solver.TraceOfDampedInverse(jt_j, beta, alpha);
      if (std::isfinite(trace)) gamma = num_parameters - alpha * trace;
    }
    ssw = trial_ssw;
    update_hyperparameters();
    objective = beta * sse + alpha * ssw;
    values.mu = mu;
    values.step = step.norm();
    values.effective_parameters = gamma;
    values.sum_squared_weights = ssw;
    running = monitor.EndEpoch(*x, sse / num_errors, gradient_norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
