#include "propsense/train/epoch_monitor.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace propsense::train {
namespace {

std::string DefaultMessage(StopReason reason) {
  // MATLAB's stop strings where it has one (tr.stop).
  switch (reason) {
    case StopReason::kMaxEpochs: return "Maximum epoch reached.";
    case StopReason::kGoal: return "Performance goal met.";
    case StopReason::kMinGradient: return "Minimum gradient reached.";
    case StopReason::kMaxFail: return "Validation stop.";
    case StopReason::kMaxTime: return "Maximum time elapsed.";
    case StopReason::kMuMax: return "Maximum MU reached.";
    case StopReason::kMinStep: return "Minimum step size reached.";
    case StopReason::kUserRequest: return "User stop.";
    case StopReason::kNonFiniteCost: return "Cost or gradient not finite.";
    case StopReason::kInvalidOptions: return "Invalid options.";
    case StopReason::kNone: break;
  }
  return {};
}

}  // namespace

EpochMonitor::EpochMonitor(std::string_view algorithm, const StoppingCriteria& stopping,
                           double default_min_gradient, int default_max_fail,
                           const TrainingHooks& hooks)
    : stopping_(stopping),
      min_gradient_(stopping.min_gradient.value_or(default_min_gradient)),
      max_fail_(stopping.max_fail.value_or(default_max_fail)),
      hooks_(hooks),
      start_time_(std::chrono::steady_clock::now()) {
  summary_.algorithm = std::string(algorithm);
  validation_stopping_ = max_fail_ > 0 && static_cast<bool>(hooks_.validation_cost);
}

double EpochMonitor::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
}

void EpochMonitor::Stop(StopReason reason, std::string message) {
  if (stopped()) return;
  summary_.stop_reason = reason;
  summary_.message = message.empty() ? DefaultMessage(reason) : std::move(message);
}

void EpochMonitor::NoteEvaluation(bool finite) {
  consecutive_non_finite_ = finite ? 0 : consecutive_non_finite_ + 1;
  if (consecutive_non_finite_ >= kMaxConsecutiveNonFinite) {
    Stop(StopReason::kNonFiniteCost,
         "Cost or gradient not finite in " + std::to_string(consecutive_non_finite_) +
             " evaluations in a row; returning the last good iterate.");
  }
}

bool EpochMonitor::TimeExceeded() {
  if (elapsed_s() > stopping_.max_time_s) {
    Stop(StopReason::kMaxTime);
    return true;
  }
  return false;
}

bool EpochMonitor::Start(const Eigen::Ref<const Vector>& x, double cost, double gradient_norm,
                         const EpochValues& values) {
  started_ = true;
  epoch_ = 0;
  last_x_ = x;
  best_x_ = x;
  summary_.initial_cost = cost;
  if (!std::isfinite(cost) || !std::isfinite(gradient_norm)) {
    Stop(StopReason::kNonFiniteCost, "Cost or gradient not finite at the starting point.");
    return false;
  }
  return Record(x, cost, gradient_norm, values);
}

bool EpochMonitor::EndEpoch(const Eigen::Ref<const Vector>& x, double cost,
                            double gradient_norm, const EpochValues& values) {
  if (stopped()) return false;
  if (!std::isfinite(cost) || !std::isfinite(gradient_norm)) {
    // The iterate is not recorded: the run returns the last good one.
    Stop(StopReason::kNonFiniteCost);
    return false;
  }
  ++epoch_;
  return Record(x, cost, gradient_norm, values);
}

bool EpochMonitor::Record(const Eigen::Ref<const Vector>& x, double cost, double gradient_norm,
                          const EpochValues& values) {
  EpochRecord record;
  record.epoch = epoch_;
  record.cost = cost;
  record.gradient_norm = gradient_norm;
  record.step = values.step;
  record.mu = values.mu;
  record.lambda = values.lambda;
  record.effective_parameters = values.effective_parameters;
  record.sum_squared_weights = values.sum_squared_weights;
  last_x_ = x;
  if (hooks_.validation_cost) {
    record.validation_cost = hooks_.validation_cost(x);
    // MATLAB rule: a rise above the best counts, a new best resets, equal changes nothing.
    // A NaN validation cost counts as a rise.
    if (record.validation_cost < best_validation_cost_) {
      best_validation_cost_ = record.validation_cost;
      validation_failures_ = 0;
      best_record_ = static_cast<int>(summary_.record.size());
      best_x_ = x;
    } else if (!(record.validation_cost <= best_validation_cost_)) {
      ++validation_failures_;
    }
  }
  if (hooks_.test_cost) record.test_cost = hooks_.test_cost(x);
  record.validation_failures = validation_failures_;
  record.time_s = elapsed_s();
  summary_.record.push_back(record);

  if (hooks_.on_epoch && !hooks_.on_epoch(summary_.record.back())) {
    Stop(StopReason::kUserRequest);
  } else if (cost <= stopping_.goal) {
    Stop(StopReason::kGoal);
  } else if (gradient_norm <= min_gradient_) {
    Stop(StopReason::kMinGradient);
  } else if (validation_stopping_ && validation_failures_ >= max_fail_) {
    Stop(StopReason::kMaxFail);
  } else if (record.time_s > stopping_.max_time_s) {
    Stop(StopReason::kMaxTime);
  } else if (epoch_ >= stopping_.max_epochs) {
    Stop(StopReason::kMaxEpochs);
  }
  return !stopped();
}

TrainingSummary EpochMonitor::Finish(Vector* x) {
  if (!stopped()) Stop(StopReason::kMaxEpochs);
  summary_.epochs = epoch_;
  summary_.training_time_s = elapsed_s();
  summary_.num_cost_evaluations = num_cost_evaluations_;
  summary_.num_gradient_evaluations = num_gradient_evaluations_;
  if (!started_ || summary_.record.empty()) {
    // Nothing recorded (non-finite start): x is left as given.
    return summary_;
  }
  int returned = static_cast<int>(summary_.record.size()) - 1;
  if (validation_stopping_) {
    returned = best_record_;
    *x = best_x_;
  } else {
    *x = last_x_;
  }
  const EpochRecord& chosen = summary_.record[static_cast<size_t>(returned)];
  summary_.best_epoch = chosen.epoch;
  summary_.final_cost = chosen.cost;
  summary_.best_validation_cost = chosen.validation_cost;
  summary_.test_cost_at_best = chosen.test_cost;
  summary_.effective_parameters = chosen.effective_parameters;
  summary_.sum_squared_weights = chosen.sum_squared_weights;
  return summary_;
}

TrainingSummary EpochMonitor::Invalid(std::string_view algorithm, std::string message) {
  TrainingSummary summary;
  summary.algorithm = std::string(algorithm);
  summary.stop_reason = StopReason::kInvalidOptions;
  summary.message = std::move(message);
  return summary;
}

}  // namespace propsense::train
