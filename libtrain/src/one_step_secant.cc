#include "propsense/train/one_step_secant.h"

#include <cmath>
#include <limits>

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
  LineSearchState search = LineSearchState::Start(line_search_options);
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    gradient = state.VectorOf("gradient", n);
    direction = state.VectorOf("direction", n);
    search = internal::LoadSearchState(state);
  } else {
    running = internal::StartAt(f, *x, monitor, &cost, &gradient);
    direction = -gradient;
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->vectors["gradient"] = gradient;
    state->vectors["direction"] = direction;
    internal::SaveSearchState(search, state);
  });
  while (running) {
    // MATLAB R2012b trainoss: ch_perf = perf at epoch 0, the last cost change after.
    if (monitor.epoch() == 0) {
      search.Restart(cost);
    } else {
      search.Advance(cost);
    }
    const LineSearchResult found = internal::SearchAlongDirectionMatlab(
        line_search, line_search_options, f, *x, direction, cost, gradient, &search, monitor,
        &x_new, &gradient_new);
    if (found.step == 0.0) break;  // no lower finite cost along the direction; monitor stopped
    s = found.step * direction;  // MATLAB's dX = a d
    y = gradient_new - gradient;
    x->swap(x_new);
    gradient.swap(gradient_new);
    cost = found.cost;
    const int epoch = monitor.epoch() + 1;  // the epoch this direction is for
    const double sy = s.dot(y);
    if (epoch % n == 0 || sy == 0.0) {
      direction = -gradient;
    } else {
      // Battiti (1992) one-step secant: d = -g + A s + B y,
      // A = -(1 + y^T y / s^T y) s^T g / s^T y + y^T g / s^T y,  B = s^T g / s^T y.
      const double b = s.dot(gradient) / sy;
      const double a = -(1.0 + y.dot(y) / sy) * b + y.dot(gradient) / sy;
      direction = -gradient + a * s + b * y;
    }
    // MATLAB restarts when g . d > 0 (also here when the direction is not finite).
    if (!(gradient.dot(direction) <= 0.0)) direction = -gradient;
    EpochValues values;
    values.step = found.step;
    running = monitor.EndEpoch(*x, cost, gradient.norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
