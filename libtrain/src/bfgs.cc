#include "propsense/train/bfgs.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "internal/evaluate.h"
#include "internal/first_step.h"
#include "internal/matlab_rank.h"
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
  Vector previous_gradient(n), gradient_change(n), step = Vector::Zero(n), direction(n);
  // MATLAB R2012b trainbfg keeps the Hessian approximation H itself (Gill, Murray & Wright 1981
  // p. 119) and solves H d = -g each epoch.
  Matrix hessian = Matrix::Identity(n, n), hessian_before(n, n);
  LineSearchState search = LineSearchState::Start(line_search_options);
  bool restart = true;  // MATLAB: the first epoch, and after a step a <= tol
  int zero_steps = 0;   // consecutive a = 0
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    gradient = state.VectorOf("gradient", n);
    previous_gradient = state.VectorOf("previous_gradient", n);
    direction = state.VectorOf("direction", n);
    step = state.VectorOf("step", n);
    hessian = state.MatrixOf("hessian", n, n);
    search = internal::LoadSearchState(state);
    restart = state.Scalar("restart") != 0.0;
    zero_steps = static_cast<int>(state.Scalar("zero_steps", 0.0, 2.0));
  } else {
    running = internal::StartAt(f, *x, monitor, &cost, &gradient);
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->vectors["gradient"] = gradient;
    state->vectors["previous_gradient"] = previous_gradient;
    state->vectors["direction"] = direction;
    state->vectors["step"] = step;
    state->matrices["hessian"] = hessian;
    internal::SaveSearchState(search, state);
    state->scalars["restart"] = restart ? 1.0 : 0.0;
    state->scalars["zero_steps"] = zero_steps;
  });
  while (running) {
    if (restart) {
      search.Restart(cost);  // ch_perf = perf
      previous_gradient = gradient;
      hessian.setIdentity();
      direction = -gradient;
    } else {
      search.Advance(cost);
      gradient_change = gradient - previous_gradient;
      hessian_before = hessian;
      // BFGS update of H (Gill, Murray & Wright 1981 p. 119, with H s = -a g_old):
      // H += g_old g_old^T / (g_old^T d) + y y^T / (y^T s); MATLAB adds each term only when its
      // denominator is non-zero and keeps H when the result has a NaN or is rank deficient.
      const double den1 = previous_gradient.dot(direction);
      const double den2 = gradient_change.dot(step);
      if (den1 != 0.0) hessian.noalias() += previous_gradient * previous_gradient.transpose() / den1;
      if (den2 != 0.0) hessian.noalias() += gradient_change * gradient_change.transpose() / den2;
      if (hessian.hasNaN() || !internal::MatlabFullRank(hessian)) hessian = hessian_before;
      direction = -hessian.partialPivLu().solve(gradient);
      if (!(gradient.dot(direction) <= 0.0)) {  // MATLAB: g . d > 0 resets to I and -g
        hessian.setIdentity();
        direction = -gradient;
      }
      previous_gradient = gradient;
    }
    const LineSearchResult found = internal::SearchAlongDirectionMatlab(
        line_search, line_search_options, f, *x, direction, cost, gradient, &search, monitor,
        &x_new, &gradient_new, /*stop_on_zero_step=*/false);
    if (monitor.stopped()) break;  // only non-finite costs along the direction
    // A step a <= tol restarts from H = I (MATLAB). A second zero step in a row repeats the
    // same restarted search from the same state, so MATLAB would only repeat the epoch: stop.
    zero_steps = found.step == 0.0 ? zero_steps + 1 : 0;
    if (zero_steps >= 2) {
      monitor.Stop(StopReason::kMinStep);
      break;
    }
    restart = found.step <= search.tolerance;
    step = found.step * direction;  // MATLAB's dX = a d
    if (found.step != 0.0) {
      x->swap(x_new);
      gradient.swap(gradient_new);
      cost = found.cost;
    }
    EpochValues values;
    values.step = found.step;
    running = monitor.EndEpoch(*x, cost, gradient.norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
