#include "propsense/train/levenberg_marquardt.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "internal/damped_solve.h"
#include "internal/evaluate.h"
#include "internal/option_check.h"
#include "propsense/train/epoch_monitor.h"

namespace propsense::train {

bool LevenbergMarquardtOptions::IsValid(std::string* error) const {
  using internal::Require;
  return Require(mu > 0.0 && std::isfinite(mu), "levenberg_marquardt.mu", "must be > 0", mu,
                 error) &&
         Require(mu_decrease > 0.0 && mu_decrease < 1.0, "levenberg_marquardt.mu_decrease",
                 "must be in (0, 1)", mu_decrease, error) &&
         Require(mu_increase > 1.0 && std::isfinite(mu_increase),
                 "levenberg_marquardt.mu_increase", "must be > 1", mu_increase, error) &&
         Require(mu_max > mu, "levenberg_marquardt.mu_max", "must be > levenberg_marquardt.mu",
                 mu_max, error);
}

TrainingSummary MinimizeLevenbergMarquardt(LeastSquaresFunction& f,
                                           const LevenbergMarquardtOptions& options,
                                           const StoppingCriteria& stopping, Vector* x,
                                           const TrainingHooks& hooks) {
  constexpr std::string_view kName = "trainlm";
  std::string error;
  if (!options.IsValid(&error) || !stopping.IsValid(&error)) {
    return EpochMonitor::Invalid(kName, error);
  }
  const Eigen::Index m = f.num_residuals();
  if (m <= 0) return EpochMonitor::Invalid(kName, "f.num_residuals() must be > 0");
  EpochMonitor monitor(kName, stopping, kLevenbergMarquardtMinGradient, 6, hooks);
  const Eigen::Index n = x->size();
  internal::DampedSolver solver(n, options.use_lapack);
  Vector jt_r(n), rhs(n), step(n), x_trial(n);
  Matrix jt_j(n, n);
  double sum_squared = 0.0;
  double cost = 0.0;
  double mu = options.mu;
  EpochValues values;
  values.mu = mu;
  // |grad cost| for cost = r^T r / m: 2 |J^T r| / m.
  const auto gradient_norm = [&] { return 2.0 * jt_r.norm() / static_cast<double>(m); };
  const auto normal_equations = [&](const Vector& at) {
    monitor.CountGradientEvaluations();
    return f.EvaluateNormalEquations(at, &sum_squared, &jt_r, &jt_j) &&
           std::isfinite(sum_squared) && jt_r.allFinite() && jt_j.allFinite();
  };
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    mu = state.Scalar("mu", std::numeric_limits<double>::min(), std::numeric_limits<double>::max());  // > 0, else the mu loop would not end
    jt_r = state.VectorOf("jt_r", n);
    jt_j = state.MatrixOf("jt_j", n, n);  // stored, not recomputed: the resume is bit-exact
  } else if (!internal::EvaluateCost(f, *x, monitor, &cost) || !normal_equations(*x)) {
    monitor.Start(*x, std::numeric_limits<double>::quiet_NaN(), 0.0, values);
    running = false;
  } else {
    running = monitor.Start(*x, cost, gradient_norm(), values);
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->scalars["mu"] = mu;
    state->vectors["jt_r"] = jt_r;
    state->matrices["jt_j"] = jt_j;
  });
  // R2012b trainlm normalises J^T J and J^T e by the number of error elements for mse, so mu
  // damps the mean (Hagan & Menhaj 1994 step on the mse scale); kLegacy uses the plain sums.
  const double normalisation =
      options.release == LevenbergMarquardtRelease::kR2012b ? 1.0 / static_cast<double>(m) : 1.0;
  while (running) {
    // MATLAB trainlm stops at the start of an epoch when mu >= mu_max.
    if (mu >= options.mu_max) {
      monitor.Stop(StopReason::kMuMax);
      break;
    }
    // Increase mu until the cost falls (MATLAB trainlm).
    bool accepted = false;
    double trial_cost = 0.0;
    rhs.noalias() = normalisation * jt_r;
    while (mu <= options.mu_max) {
      // (J^T J / m + mu I) dx = -J^T r / m   (R2012b; kLegacy: m = 1)
      if (solver.Solve(jt_j, normalisation, mu, rhs, &step)) {
        x_trial.noalias() = *x + step;
        if (internal::EvaluateCost(f, x_trial, monitor, &trial_cost) && trial_cost < cost) {
          accepted = true;
          mu = std::max(mu * options.mu_decrease, kLevenbergMarquardtMuFloor);
          break;
        }
      }
      mu *= options.mu_increase;
      if (monitor.stopped() || monitor.TimeExceeded()) break;
    }
    if (!accepted) {
      if (monitor.stopped()) break;  // time or non-finite trials
      // The epoch in which mu passed mu_max counts, weights unchanged (MATLAB R2012b); the
      // stop comes from the mu test at the start of the next epoch.
      values.mu = mu;
      values.step = 0.0;
      running = monitor.EndEpoch(*x, cost, gradient_norm(), values);
      continue;
    }
    x->swap(x_trial);
    cost = trial_cost;
    if (!normal_equations(*x)) {
      monitor.Stop(StopReason::kNonFiniteCost,
                   "Jacobian not finite after an LM step; returning the last good iterate.");
      break;
    }
    values.mu = mu;
    values.step = step.norm();
    running = monitor.EndEpoch(*x, cost, gradient_norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
