#include "propsense/train/bfgs.h"

#include <cmath>

#include "internal/evaluate.h"
#include "internal/first_step.h"
#include "propsense/train/epoch_monitor.h"

namespace propsense::train {

TrainingSummary MinimizeBfgs(DifferentiableFunction& f, LineSearchType line_search,
                             const LineSearchOptions& line_search_options,
                             const StoppingCriteria& stopping, Vector* x,
                             const TrainingHooks& hooks) {
  constexpr std::string_view kName = "trainbfg";
  std::string error;
  if (!line_search_options.IsValid(&error) || !stopping.IsValid(&error)) {
    return EpochMonitor::Invalid(kName, error);
  }
  EpochMonitor monitor(kName, stopping, kBfgsMinGradient, 6, hooks);
  const Eigen::Index n = x->size();
  double cost = 0.0;
  Vector gradient(n);
  Vector x_new(n), gradient_new(n);
  Vector s(n), y(n), hy(n), direction(n);
  Matrix inverse_hessian = Matrix::Identity(n, n);
  double previous_cost_change = 0.0;
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    gradient = state.VectorOf("gradient", n);
    direction = state.VectorOf("direction", n);
    inverse_hessian = state.MatrixOf("inverse_hessian", n, n);
    previous_cost_change = state.Scalar("previous_cost_change");
  } else {
    running = internal::StartAt(f, *x, monitor, &cost, &gradient);
    direction = -gradient;
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->vectors["gradient"] = gradient;
    state->vectors["direction"] = direction;
    state->matrices["inverse_hessian"] = inverse_hessian;
    state->scalars["previous_cost_change"] = previous_cost_change;
  });
  while (running) {
    const LineSearchResult found = internal::SearchAlongDirection(
        line_search, line_search_options, f, *x, direction, cost, gradient, previous_cost_change,
        /*quasi_newton=*/true, monitor, &x_new, &gradient_new);
    if (found.step == 0.0) break;  // no lower finite cost along the direction; monitor stopped
    previous_cost_change = found.cost - cost;
    s = x_new - *x;
    y = gradient_new - gradient;
    x->swap(x_new);
    gradient.swap(gradient_new);
    cost = found.cost;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      // BFGS update of the inverse Hessian (Dennis & Schnabel 1983 ch. 9, inverse form):
      // H+ = H + ((s^T y + y^T H y) / (s^T y)^2) s s^T - (H y s^T + s y^T H) / s^T y.
      hy.noalias() = inverse_hessian * y;
      const double yhy = y.dot(hy);
      inverse_hessian.noalias() += ((sy + yhy) / (sy * sy)) * (s * s.transpose());
      inverse_hessian.noalias() -= (hy * s.transpose() + s * hy.transpose()) / sy;
    }
    direction.noalias() = -inverse_hessian * gradient;
    if (!(gradient.dot(direction) < 0.0) || !direction.allFinite()) {
      inverse_hessian.setIdentity();  // not downhill: restart from steepest descent
      direction = -gradient;
    }
    EpochValues values;
    values.step = found.step;
    running = monitor.EndEpoch(*x, cost, gradient.norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
