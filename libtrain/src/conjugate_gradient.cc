#include "propsense/train/conjugate_gradient.h"

#include <cmath>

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
  Vector direction(n), gradient_change(n);
  // Powell–Beale: the direction searched at the last restart t and the gradient change along it.
  Vector restart_direction(n), restart_gradient_change(n);
  bool have_restart_pair = false;
  bool restart_pair_pending = false;
  int epochs_since_restart = 0;
  Vector next(n);
  double previous_cost_change = 0.0;
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    cost = state.Scalar("cost");
    gradient = state.VectorOf("gradient", n);
    direction = state.VectorOf("direction", n);
    previous_cost_change = state.Scalar("previous_cost_change");  // the first trial step
    if (powell_beale) {
      restart_direction = state.VectorOf("restart_direction", n);
      restart_gradient_change = state.VectorOf("restart_gradient_change", n);
      have_restart_pair = state.Scalar("have_restart_pair") != 0.0;
      restart_pair_pending = state.Scalar("restart_pair_pending") != 0.0;
      epochs_since_restart =
          static_cast<int>(state.Scalar("epochs_since_restart", 0.0, static_cast<double>(n)));
    }
  } else {
    running = internal::StartAt(f, *x, monitor, &cost, &gradient);
    direction = -gradient;
    if (powell_beale) {  // the starting steepest-descent direction is the first restart
      restart_direction = direction / direction.norm();
      restart_pair_pending = true;
    }
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->scalars["cost"] = cost;
    state->vectors["gradient"] = gradient;
    state->vectors["direction"] = direction;
    state->scalars["previous_cost_change"] = previous_cost_change;
    if (powell_beale) {
      state->vectors["restart_direction"] = restart_direction;
      // Only meaningful once a restart pair exists; zero-filled before, so the file stays finite.
      state->vectors["restart_gradient_change"] =
          have_restart_pair ? restart_gradient_change : Vector(Vector::Zero(n));
      state->scalars["have_restart_pair"] = have_restart_pair ? 1.0 : 0.0;
      state->scalars["restart_pair_pending"] = restart_pair_pending ? 1.0 : 0.0;
      state->scalars["epochs_since_restart"] = epochs_since_restart;
    }
  });
  while (running) {
    if (powell_beale) direction /= direction.norm();  // traincgb normalises (ref §2c)
    const LineSearchResult found = internal::SearchAlongDirection(
        line_search, line_search_options, f, *x, direction, cost, gradient, previous_cost_change,
        /*quasi_newton=*/false, monitor, &x_new, &gradient_new);
    if (found.step == 0.0) break;  // no lower finite cost along the direction; monitor stopped
    previous_cost_change = found.cost - cost;
    gradient_change = gradient_new - gradient;
    const double old_gradient_squared = gradient.squaredNorm();
    const double gradient_product = gradient.dot(gradient_new);
    x->swap(x_new);
    gradient.swap(gradient_new);
    cost = found.cost;
    ++epochs_since_restart;
    if (restart_pair_pending) {
      restart_gradient_change = gradient_change;  // g_{t+1} - g_t along d_t
      restart_pair_pending = false;
      have_restart_pair = true;
    }
    const int epoch = monitor.epoch() + 1;
    const double gradient_squared = gradient.squaredNorm();
    if (!powell_beale) {
      if (epoch % n == 0) {
        direction = -gradient;  // restart every n epochs
      } else {
        const double z =
            update == ConjugateGradientUpdate::kFletcherReeves
                ? gradient_squared / old_gradient_squared  // Fletcher & Reeves (1964)
                : gradient.dot(gradient_change) / old_gradient_squared;  // Polak & Ribiere (1969)
        direction = -gradient + z * direction;
      }
      if (gradient.dot(direction) >= 0.0) direction = -gradient;
    } else {
      // Powell (1977) restart test: |g_{k-1}^T g_k| >= 0.2 |g_k|^2, or n epochs since restart.
      const bool restart =
          std::abs(gradient_product) >= 0.2 * gradient_squared || epochs_since_restart >= n;
      const double z1 = gradient.dot(gradient_change) / direction.dot(gradient_change);
      if (restart) {
        // New restart direction d_t = -g + Z1 d_{k-1}; its gradient change arrives next epoch.
        direction = -gradient + z1 * direction;
        restart_direction = direction / direction.norm();
        restart_pair_pending = true;
        have_restart_pair = false;
        epochs_since_restart = 0;
      } else {
        // Beale (1972) three-term direction: -g + Z1 d_{k-1} + Z2 d_t.
        next = -gradient + z1 * direction;
        if (have_restart_pair) {
          const double z2 = gradient.dot(restart_gradient_change) /
                            restart_direction.dot(restart_gradient_change);
          if (std::isfinite(z2)) next += z2 * restart_direction;
        }
        direction.swap(next);
      }
      // Not sufficiently downhill: steepest descent, and the next epoch restarts.
      if (!direction.allFinite() ||
          gradient.dot(direction) >= -0.001 * std::sqrt(gradient_squared) * direction.norm()) {
        direction = -gradient;
        restart_direction = direction;
        restart_pair_pending = true;
        have_restart_pair = false;
        epochs_since_restart = 0;
      }
    }
    EpochValues values;
    values.step = found.step;
    running = monitor.EndEpoch(*x, cost, std::sqrt(gradient_squared), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
