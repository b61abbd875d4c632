#include "propsense/train/incremental.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <vector>

#include "propsense/train/epoch_monitor.h"
#include "propsense/train/error.h"

namespace propsense::train {
namespace {

std::uint64_t UniformBelow(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t r = rng();
  while (r >= limit) r = rng();
  return r % n;
}

}  // namespace

bool IncrementalOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!std::isfinite(learning_rate) || !(learning_rate > 0.0)) {
    return fail("incremental.learning_rate must be finite and > 0");
  }
  if (!std::isfinite(momentum) || momentum < 0.0 || momentum >= 1.0) {
    return fail("incremental.momentum must be in [0, 1)");
  }
  return stopping.IsValid(error);
}

TrainingSummary TrainIncremental(NetworkObjective& objective, const IncrementalOptions& options,
                                 Vector* x, const TrainingHooks& hooks) {
  constexpr std::string_view kName = "incremental";
  std::string error;
  if (!options.IsValid(&error)) return EpochMonitor::Invalid(kName, error);
  if (x->size() != objective.num_parameters()) {
    return EpochMonitor::Invalid(kName, "incremental: x has " + std::to_string(x->size()) +
                                            " values; the network has " +
                                            std::to_string(objective.num_parameters()) +
                                            " parameters");
  }
  // The batch trainers' epoch driver: same record, hooks and stopping rules (epoch_monitor.h).
  // Defaults as MATLAB traingd: min_grad 1e-5, max_fail 6.
  EpochMonitor monitor(kName, options.stopping, 1e-5, 6, hooks);
  const Eigen::Index n = objective.num_samples();
  const Eigen::Index p = objective.num_parameters();
  // grad(1/2 sum_k e_k^2) = (K / 2) grad(mean_k e_k^2), EvaluateSample giving the latter.
  const double half_sum_factor = 0.5 * static_cast<double>(objective.targets().rows());
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::mt19937_64 rng(options.seed);
  Vector gradient(p), sample_gradient(p), step = Vector::Zero(p);
  EpochValues values;
  values.step = options.learning_rate;

  double cost = 0.0;
  bool ok = true;
  bool running;
  if (hooks.resume != nullptr) {
    const TrainerState& state = *hooks.resume;
    running = monitor.Resume(state, x);
    step = state.VectorOf("step", p);  // momentum's previous change
    // The sample order carries from epoch to epoch (each shuffle permutes the last order).
    const std::vector<std::int64_t>& saved = state.IntegersOf("order", order.size());
    std::vector<bool> seen(order.size(), false);
    for (std::size_t i = 0; i < saved.size(); ++i) {
      const std::int64_t v = saved[i];
      if (v < 0 || v >= n || seen[static_cast<std::size_t>(v)]) {
        throw InputError("checkpoint: trainer state 'order' is not a permutation of the " +
                         std::to_string(n) + " training samples (entry " + std::to_string(i) + ")");
      }
      seen[static_cast<std::size_t>(v)] = true;
      order[i] = static_cast<Eigen::Index>(v);
    }
    std::istringstream rng_text(state.Text("rng"));
    rng_text >> rng;  // std::mt19937_64's textual state (the standard's round-trip format)
    if (rng_text.fail()) throw InputError("checkpoint: trainer state 'rng' is not an mt19937_64 state");
  } else {
    ok = objective.Evaluate(*x, &cost, &gradient);
    monitor.CountCostEvaluations();
    monitor.CountGradientEvaluations();
    if (!ok) cost = std::numeric_limits<double>::quiet_NaN();
    running = monitor.Start(*x, cost, gradient.norm(), values);
  }
  monitor.SetStateWriter([&](TrainerState* state) {
    state->vectors["step"] = step;
    state->integers["order"].assign(order.begin(), order.end());
    std::ostringstream rng_text;
    rng_text << rng;
    state->texts["rng"] = rng_text.str();
  });
  while (running) {
    if (options.shuffle) {
      for (Eigen::Index k = n - 1; k > 0; --k) {  // Fisher–Yates
        const Eigen::Index j =
            static_cast<Eigen::Index>(UniformBelow(rng, static_cast<std::uint64_t>(k + 1)));
        std::swap(order[static_cast<std::size_t>(k)], order[static_cast<std::size_t>(j)]);
      }
    }
    bool finite = true;
    for (const Eigen::Index sample : order) {
      double sample_cost = 0.0;
      finite = objective.EvaluateSample(*x, sample, &sample_cost, &sample_gradient);
      monitor.CountGradientEvaluations();
      if (!finite) break;
      // FANN fann_update_weights: delta = -eta * dE/dw + momentum * previous delta.
      step = (-options.learning_rate * half_sum_factor) * sample_gradient + options.momentum * step;
      *x += step;
    }
    if (finite && x->allFinite()) {
      ok = objective.Evaluate(*x, &cost, &gradient);
      monitor.CountCostEvaluations();
      monitor.CountGradientEvaluations();
    } else {
      ok = false;
    }
    if (!ok) {
      monitor.Stop(StopReason::kNonFiniteCost,
                   "non-finite error in epoch " + std::to_string(monitor.epoch() + 1) +
                       "; weights of epoch " + std::to_string(monitor.epoch()) + " kept");
      break;
    }
    running = monitor.EndEpoch(*x, cost, gradient.norm(), values);
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
