#include "propsense/train/one_step_secant.h"

#include <cmath>

#include "internal/evaluate.h"
#include "internal/first_step.h"
#include "propsense/train/epoch_monitor.h"

namespace propsense::train {

TrainingSummary MinimizeOneStepSecant(DifferentiableFunction& f, LineSearchType line_search,
                                      const LineSearchOptions& line_search_options,
                                      const StoppingCriteria& stopping, Vector* x,
                                      const TrainingHooks& hooks) {
  constexpr std::string_view kName = "trainoss";
  std::string error;
  if (!line_search_options.IsValid(&error) || !stopping.IsValid(&error)) {
    return EpochMonitor::Invalid(kName, error);
  }
  EpochMonitor monitor(kName, stopping, kOneStepSecantMinGradient, 6, hooks);
  const Eigen::Index n = x->size();
  double cost = 0.0;
  Vector gradient(n);
  Vector x_new(n), gradient_new(n);
  Vector s(n), y(n);
  Vector direction(n);
  double previous_cost_change = 0.0;
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    gradient = state.VectorOf("gradient", n);
    direction = state.VectorOf("direction", n);
    previous_cost_change = state.Scalar("previous_cost_change");
  } else {
    running = internal::StartAt(f, *x, monitor, &cost, &gradient);
    direction = -gradient;
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->vectors["gradient"] = gradient;
    state->vectors["direction"] = direction;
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
    const int epoch = monitor.epoch() + 1;
    const double sy = s.dot(y);
    if (epoch % n == 0 || !(sy > 0.0)) {
      direction = -gradient;
    } else {
      // Battiti (1992) one-step secant: d = -g + A s + B y,
      // A = -(1 + y^T y / s^T y) s^T g / s^T y + y^T g / s^T y,  B = s^T g / s^T y.
      const double sg = s.dot(gradient);
      const double a = -(1.0 + y.squaredNorm() / sy) * sg / sy + y.dot(gradient) / sy;
      const double b = sg / sy;
      direction = -gradient + a * s + b * y;
    }
    if (!(gradient.dot(direction) < 0.0)) direction = -gradient;
    EpochValues values;
    values.step = found.step;
    running = monitor.EndEpoch(*x, cost, gradient.norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
