#include "propsense/train/incremental.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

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
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  TrainingSummary summary;
  summary.algorithm = "incremental";
  std::string error;
  if (!options.IsValid(&error)) {
    summary.stop_reason = StopReason::kInvalidOptions;
    summary.message = error;
    return summary;
  }
  if (x->size() != objective.num_parameters()) {
    summary.stop_reason = StopReason::kInvalidOptions;
    summary.message = "incremental: x has " + std::to_string(x->size()) + " values; the network has " +
                      std::to_string(objective.num_parameters()) + " parameters";
    return summary;
  }
  const StoppingCriteria& stop = options.stopping;
  const double min_gradient = stop.min_gradient.value_or(1e-5);
  const int max_fail = stop.max_fail.value_or(6);
  const bool validate = hooks.validation_cost && max_fail > 0;
  const Eigen::Index n = objective.num_samples();
  const Eigen::Index p = objective.num_parameters();
  // grad(1/2 sum_k e_k^2) = (K / 2) grad(mean_k e_k^2), EvaluateSample giving the latter.
  const double half_sum_factor = 0.5 * static_cast<double>(objective.targets().rows());

  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::mt19937_64 rng(options.seed);
  Vector gradient(p), sample_gradient(p), step = Vector::Zero(p);
  Vector last_good = *x, best = *x;
  double best_validation = std::numeric_limits<double>::infinity();
  double test_at_best = std::numeric_limits<double>::quiet_NaN();
  int validation_failures = 0;
  double cost = 0.0;

  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  auto finish = [&](StopReason reason, std::string message) {
    summary.stop_reason = reason;
    summary.message = std::move(message);
    if (validate && std::isfinite(best_validation)) *x = best;
    double final_cost = std::numeric_limits<double>::quiet_NaN();
    if (objective.Evaluate(*x, &final_cost, nullptr)) summary.final_cost = final_cost;
    ++summary.num_cost_evaluations;
    if (validate) {
      summary.best_validation_cost = best_validation;
      summary.test_cost_at_best = test_at_best;
    } else {
      summary.best_epoch = summary.epochs;
      if (hooks.test_cost) summary.test_cost_at_best = hooks.test_cost(*x);
    }
    summary.training_time_s = elapsed();
    return summary;
  };

  for (int epoch = 0;; ++epoch) {
    if (epoch > 0) {
      if (options.shuffle) {
        for (Eigen::Index k = n - 1; k > 0; --k) {  // Fisher–Yates
          const auto j = static_cast<Eigen::Index>(UniformBelow(rng, static_cast<std::uint64_t>(k + 1)));
          std::swap(order[static_cast<std::size_t>(k)], order[static_cast<std::size_t>(j)]);
        }
      }
      bool finite = true;
      for (const Eigen::Index sample : order) {
        double sample_cost = 0.0;
        finite = objective.EvaluateSample(*x, sample, &sample_cost, &sample_gradient);
        ++summary.num_gradient_evaluations;
        if (!finite) break;
        // FANN fann_update_weights: delta = -eta * dE/dw + momentum * previous delta.
        step = (-options.learning_rate * half_sum_factor) * sample_gradient + options.momentum * step;
        *x += step;
      }
      if (!finite || !x->allFinite()) {
        *x = last_good;
        return finish(StopReason::kNonFiniteCost,
                      "non-finite error in epoch " + std::to_string(epoch) +
                          "; weights of epoch " + std::to_string(epoch - 1) + " kept");
      }
      summary.epochs = epoch;
    }
    const bool ok = objective.Evaluate(*x, &cost, &gradient);
    ++summary.num_cost_evaluations;
    ++summary.num_gradient_evaluations;
    if (!ok) {
      *x = last_good;
      if (epoch == 0) summary.epochs = 0;
      return finish(StopReason::kNonFiniteCost, "non-finite training cost at epoch " + std::to_string(epoch));
    }
    last_good = *x;
    if (epoch == 0) summary.initial_cost = cost;
    EpochRecord record;
    record.epoch = epoch;
    record.time_s = elapsed();
    record.cost = cost;
    record.gradient_norm = gradient.norm();
    record.step = options.learning_rate;
    if (hooks.validation_cost) record.validation_cost = hooks.validation_cost(*x);
    if (hooks.test_cost) record.test_cost = hooks.test_cost(*x);
    if (validate) {
      // MATLAB: a new best resets val_fail, a rise counts, an equal value changes nothing.
      if (record.validation_cost < best_validation) {
        best_validation = record.validation_cost;
        best = *x;
        summary.best_epoch = epoch;
        test_at_best = record.test_cost;
        validation_failures = 0;
      } else if (record.validation_cost > best_validation || std::isnan(record.validation_cost)) {
        ++validation_failures;
      }
    }
    record.validation_failures = validation_failures;
    summary.record.push_back(record);
    const bool keep_going = !hooks.on_epoch || hooks.on_epoch(record);
    // Same order of tests as MATLAB's training functions.
    if (cost <= stop.goal) return finish(StopReason::kGoal, "Performance goal met.");
    if (epoch >= stop.max_epochs) return finish(StopReason::kMaxEpochs, "Maximum epoch reached.");
    if (record.time_s > stop.max_time_s) return finish(StopReason::kMaxTime, "Maximum time elapsed.");
    if (record.gradient_norm < min_gradient) {
      return finish(StopReason::kMinGradient, "Minimum gradient reached.");
    }
    if (validate && validation_failures >= max_fail) {
      return finish(StopReason::kMaxFail, "Validation stop.");
    }
    if (!keep_going) return finish(StopReason::kUserRequest, "Stopped by the epoch hook.");
  }
}

}  // namespace propsense::train
