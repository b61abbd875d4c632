#include "propsense/train/conjugate_gradient.h"

#include <cmath>
#include <limits>

#include "internal/evaluate.h"
#include "internal/first_step.h"
#include "propsense/train/epoch_monitor.h"

namespace propsense::train {
namespace {

std::string_view Name(ConjugateGradientUpdate update) {
  switch (update) {
    case ConjugateGradientUpdate::kFletcherReeves: return "traincgf";
    case ConjugateGradientUpdate::kPolakRibiere: return "traincgp";
    case ConjugateGradientUpdate::kPowellBeale: return "traincgb";
  }
  return "traincg";
}

}  // namespace

TrainingSummary MinimizeConjugateGradient(DifferentiableFunction& f,
                                          ConjugateGradientUpdate update,
                                          LineSearchType line_search,
                                          const LineSearchOptions& line_search_options,
                                          const StoppingCriteria& stopping, Vector* x,
                                          const TrainingHooks& hooks) {
  const std::string_view name = Name(update);
  std::string error;
  if (!line_search_options.IsValid(&error) || !stopping.IsValid(&error)) {
    return EpochMonitor::Invalid(name, error);
  }
  EpochMonitor monitor(name, stopping, kConjugateGradientMinGradient, 6, hooks);
  const Eigen::Index n = x->size();
  const bool powell_beale = update == ConjugateGradientUpdate::kPowellBeale;
  double cost = 0.0;
  Vector gradient(n);
  Vector x_new(n), gradient_new(n);
  // MATLAB R2012b traincgf/p/b (training-reference §2c): d_old is the unnormalised direction of
  // the last update and g_old its gradient; the search runs along d = d_old / |d_old|.
  Vector direction(n), previous_direction(n), previous_gradient(n), gradient_change(n);
  double previous_gradient_squared = 0.0;
  // traincgb (Powell 1977): the restart pair of epoch t: d_t, the gradient change dg_t along it
  // and d_t . dg_t (1 while no pair, so Z2 = 0).
  Vector restart_direction = Vector::Zero(n), restart_gradient_change = Vector::Zero(n);
  double restart_curvature = 1.0;
  int restart_epoch = 1;
  LineSearchState search = LineSearchState::Start(line_search_options);
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    gradient = state.VectorOf("gradient", n);
    previous_direction = state.VectorOf("previous_direction", n);
    previous_gradient = state.VectorOf("previous_gradient", n);
    previous_gradient_squared = state.Scalar("previous_gradient_squared", 0.0,
                                             std::numeric_limits<double>::max());
    search = internal::LoadSearchState(state);
    if (powell_beale) {
      restart_direction = state.VectorOf("restart_direction", n);
      restart_gradient_change = state.VectorOf("restart_gradient_change", n);
      restart_curvature = state.Scalar("restart_curvature");
      restart_epoch = static_cast<int>(state.Scalar("restart_epoch", -1.0, 1e9));
    }
  } else {
    running = internal::StartAt(f, *x, monitor, &cost, &gradient);
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->vectors["gradient"] = gradient;
    state->vectors["previous_direction"] = previous_direction;
    state->vectors["previous_gradient"] = previous_gradient;
    state->scalars["previous_gradient_squared"] = previous_gradient_squared;
    internal::SaveSearchState(search, state);
    if (powell_beale) {
      state->vectors["restart_direction"] = restart_direction;
      state->vectors["restart_gradient_change"] = restart_gradient_change;
      state->scalars["restart_curvature"] = restart_curvature;
      state->scalars["restart_epoch"] = restart_epoch;
    }
  });
  // Steepest descent, normalised (MATLAB: -g / |g|, or -g when g = 0).
  const auto steepest_descent = [&](double gradient_norm) {
    if (gradient_norm == 0.0) {
      direction = -gradient;
    } else {
      direction = -gradient / gradient_norm;
    }
  };
  while (running) {
    const int epoch = monitor.epoch();  // MATLAB's 0-based epoch counter
    const double gradient_norm = gradient.norm();
    if (epoch == 0) {
      search.Restart(cost);  // ch_perf = perf: the first trial is max(delta, 2 perf / |g|)
      previous_gradient_squared = gradient.squaredNorm();
      previous_direction = -gradient;
      previous_gradient = gradient;
      restart_direction.setZero();
      restart_gradient_change.setZero();
      restart_curvature = 1.0;
      restart_epoch = 1;
      steepest_descent(gradient_norm);
    } else {
      search.Advance(cost);
      const double gradient_squared = gradient.squaredNorm();
      gradient_change = gradient - previous_gradient;
      if (powell_beale) {
        // Powell (1977) restart test: |g_old . g| >= 0.2 |g|^2, or N epochs since the last.
        if (std::abs(previous_gradient.dot(gradient)) >= 0.2 * gradient_squared ||
            epoch - restart_epoch >= n) {
          restart_epoch = epoch - 1;
          restart_gradient_change = gradient_change;
          restart_direction = previous_direction;
          restart_curvature = restart_direction.dot(restart_gradient_change);
        }
        // Beale (1972) three-term direction -g + Z1 d_old + Z2 d_t; Z2 = 0 right after a
        // restart and while there is no pair.
        const double z2 = (epoch == restart_epoch + 1 || restart_curvature == 0.0)
                              ? 0.0
                              : gradient.dot(restart_gradient_change) / restart_curvature;
        const double denominator = previous_direction.dot(gradient_change);
        const double z1 = denominator == 0.0 ? 0.0 : gradient.dot(gradient_change) / denominator;
        direction = -gradient + z1 * previous_direction + z2 * restart_direction;
      } else {
        double z = 0.0;  // restart every N epochs (rem(epoch, N) == 0)
        if (epoch % n != 0 && previous_gradient_squared != 0.0) {
          z = update == ConjugateGradientUpdate::kFletcherReeves
                  ? gradient_squared / previous_gradient_squared  // Fletcher & Reeves (1964)
                  : gradient_change.dot(gradient) /
                        previous_gradient_squared;  // Polak & Ribiere (1969)
        }
        direction = -gradient + z * previous_direction;
      }
      previous_gradient = gradient;
      previous_direction = direction;
      previous_gradient_squared = gradient_squared;
      const double direction_norm = direction.norm();
      if (direction_norm != 0.0) direction /= direction_norm;
      // Not a sufficient descent direction (g . d >= -0.001 |g|, d of unit length), or not
      // finite: steepest descent, and traincgb starts without a restart pair.
      if (!direction.allFinite() || !(gradient.dot(direction) < -0.001 * gradient_norm)) {
        steepest_descent(gradient_norm);
        previous_direction = -gradient;
        if (powell_beale) {
          restart_epoch = epoch;
          restart_gradient_change.setZero();
          restart_direction.setZero();
          restart_curvature = 1.0;
        }
      }
    }
    const LineSearchResult found = internal::SearchAlongDirectionMatlab(
        line_search, line_search_options, f, *x, direction, cost, gradient, &search, monitor,
        &x_new, &gradient_new);
    if (found.step == 0.0) break;  // no lower finite cost along the direction; monitor stopped
    x->swap(x_new);
    gradient.swap(gradient_new);
    cost = found.cost;
    EpochValues values;
    values.step = found.step;
    running = monitor.EndEpoch(*x, cost, gradient.norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
