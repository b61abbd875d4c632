#include "propsense/train/epoch_monitor.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "propsense/train/error.h"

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
    case StopReason::kEarlyStopping: return "Validation stop (Prechelt criterion).";
    case StopReason::kMinProgress: return "Training progress below the minimum.";
    case StopReason::kInterrupted: return "Interrupted; the checkpoint can resume the run.";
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
  prechelt_ = stopping_.validation_rule != ValidationRule::kMaxFail;
  validation_stopping_ = (prechelt_ || max_fail_ > 0) && static_cast<bool>(hooks_.validation_cost);
}

double EpochMonitor::StripProgress() const {
  // The training errors of the strip ending at this epoch (the last k records).
  const std::size_t k = static_cast<std::size_t>(stopping_.strip_length);
  strip_costs_.resize(k);
  for (std::size_t i = 0; i < k; ++i) {
    strip_costs_[i] = summary_.record[summary_.record.size() - k + i].cost;
  }
  return TrainingProgress(strip_costs_.data(), stopping_.strip_length);
}

bool EpochMonitor::PrecheltStops(double validation_cost, std::string* message) const {
  const int k = stopping_.strip_length;
  const double gl = GeneralizationLoss(validation_cost, best_validation_cost_);
  char text[160];
  switch (stopping_.validation_rule) {
    case ValidationRule::kGeneralizationLoss:
      // GL_alpha: stop after the first end-of-strip epoch with GL(t) > alpha (Prechelt 1998).
      if (gl <= stopping_.rule_alpha) return false;
      std::snprintf(text, sizeof text, "Validation stop: GL = %.6g > %.6g (Prechelt GL_alpha).",
                    gl, stopping_.rule_alpha);
      break;
    case ValidationRule::kProgressQuotient: {
      if (epoch_ < k) return false;  // P_k needs a whole strip
      const double progress = StripProgress();
      // PQ_alpha: stop when GL(t) / P_k(t) > alpha, written GL > alpha P_k so that a flat strip
      // (P_k = 0) with any loss stops (Prechelt 1998 sec. 2.1).
      if (gl <= stopping_.rule_alpha * progress) return false;
      std::snprintf(text, sizeof text,
                    "Validation stop: GL / P_%d = %.6g / %.6g > %.6g (Prechelt PQ_alpha).", k, gl,
                    progress, stopping_.rule_alpha);
      break;
    }
    case ValidationRule::kUpStrips:
      // UP_s: the validation error rose at the end of s successive strips (Prechelt 1998).
      if (rising_strips_ < stopping_.rule_strips) return false;
      std::snprintf(text, sizeof text,
                    "Validation stop: validation error rose in %d successive strips of %d epochs "
                    "(Prechelt UP_s).",
                    rising_strips_, k);
      break;
    case ValidationRule::kMaxFail: return false;
  }
  *message = text;
  return true;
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
  const int k = stopping_.strip_length;
  const bool strip_end = epoch_ % k == 0;
  bool rule_fired = false;
  std::string rule_message;
  if (hooks_.validation_cost && (!prechelt_ || strip_end)) {
    record.validation_cost = hooks_.validation_cost(x);
    if (prechelt_ && epoch_ > 0) {
      // UP_s counts strips in a row whose end validation error is above the previous strip's.
      rising_strips_ = record.validation_cost > last_strip_validation_cost_ ||
                               std::isnan(record.validation_cost)
                           ? rising_strips_ + 1
                           : 0;
    }
    last_strip_validation_cost_ = record.validation_cost;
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
  if (prechelt_ && validation_stopping_ && strip_end && epoch_ > 0) {
    // After the push: P_k reads the strip's training errors from the record, this epoch included.
    rule_fired = std::isnan(record.validation_cost) ||
                 PrecheltStops(record.validation_cost, &rule_message);
    if (rule_fired && rule_message.empty()) rule_message = "Validation error not finite.";
  }

  double progress = std::numeric_limits<double>::infinity();
  if (stopping_.min_training_progress > 0.0 && strip_end && epoch_ >= k) {
    progress = StripProgress();
  }
  if (hooks_.on_epoch && !hooks_.on_epoch(summary_.record.back())) {
    Stop(StopReason::kUserRequest);
  } else if (cost <= stopping_.goal) {
    Stop(StopReason::kGoal);
  } else if (gradient_norm <= min_gradient_) {
    Stop(StopReason::kMinGradient);
  } else if (validation_stopping_ && !prechelt_ && validation_failures_ >= max_fail_) {
    Stop(StopReason::kMaxFail);
  } else if (validation_stopping_ && rule_fired) {
    Stop(StopReason::kEarlyStopping, rule_message);
  } else if (progress < stopping_.min_training_progress) {
    char text[120];
    std::snprintf(text, sizeof text, "Training progress P_%d = %.6g below %.6g (Prechelt 1994).",
                  k, progress, stopping_.min_training_progress);
    Stop(StopReason::kMinProgress, text);
  } else if (record.time_s > stopping_.max_time_s) {
    Stop(StopReason::kMaxTime);
  } else if (epoch_ >= stopping_.max_epochs) {
    Stop(StopReason::kMaxEpochs);
  } else if (epoch_ > 0 && hooks_.interrupt != nullptr && hooks_.interrupt->load()) {
    Stop(StopReason::kInterrupted);
  }
  const bool interrupted = summary_.stop_reason == StopReason::kInterrupted;
  const bool periodic = !stopped() && hooks_.checkpoint_every > 0 && epoch_ > 0 &&
                        epoch_ % hooks_.checkpoint_every == 0;
  if (hooks_.on_checkpoint && (periodic || interrupted)) {
    TrainerState state;
    SaveState(&state);
    if (state_writer_) state_writer_(&state);
    hooks_.on_checkpoint(state);
  }
  return !stopped();
}

void EpochMonitor::SaveState(TrainerState* state) const {
  state->algorithm = summary_.algorithm;
  state->epoch = epoch_;
  state->validation_failures = validation_failures_;
  state->best_validation_cost = best_validation_cost_;
  state->best_record = best_record_;
  state->x = last_x_;
  state->best_x = best_x_;
  state->elapsed_s = elapsed_s();
  state->initial_cost = summary_.initial_cost;
  state->num_cost_evaluations = num_cost_evaluations_;
  state->num_gradient_evaluations = num_gradient_evaluations_;
  state->consecutive_non_finite = consecutive_non_finite_;
  state->rising_strips = rising_strips_;
  state->last_strip_validation_cost = last_strip_validation_cost_;
  state->record = summary_.record;
}

bool EpochMonitor::Resume(const TrainerState& state, Vector* x) {
  auto fail = [](const std::string& what) { throw InputError("checkpoint: " + what); };
  if (state.algorithm != summary_.algorithm) {
    fail("trainer state 'algorithm' is '" + state.algorithm + "', this run trains with '" +
         summary_.algorithm + "'");
  }
  if (state.x.size() != x->size() || state.best_x.size() != x->size()) {
    fail("trainer state 'x' has " + std::to_string(state.x.size()) + " weights and 'best_x' " +
         std::to_string(state.best_x.size()) + ", the network has " + std::to_string(x->size()));
  }
  if (state.epoch < 1 || state.record.size() != static_cast<std::size_t>(state.epoch) + 1) {
    fail("trainer state 'epoch' " + std::to_string(state.epoch) + " needs epoch + 1 records, got " +
         std::to_string(state.record.size()));
  }
  for (std::size_t i = 0; i < state.record.size(); ++i) {
    if (state.record[i].epoch != static_cast<int>(i)) {
      fail("trainer state 'record[" + std::to_string(i) + "].epoch' is " +
           std::to_string(state.record[i].epoch) + ", expected " + std::to_string(i));
    }
  }
  if (state.best_record < 0 || state.best_record > state.epoch) {
    fail("trainer state 'best_record' " + std::to_string(state.best_record) + " is outside [0, " +
         std::to_string(state.epoch) + "]");
  }
  if (state.validation_failures < 0 || state.consecutive_non_finite < 0 ||
      state.consecutive_non_finite >= kMaxConsecutiveNonFinite || state.rising_strips < 0 ||
      state.num_cost_evaluations < 0 || state.num_gradient_evaluations < 0) {
    fail("trainer state counters (validation_failures, consecutive_non_finite, rising_strips, "
         "evaluation counts) out of range");
  }
  if (!state.x.allFinite() || !state.best_x.allFinite() || !(state.elapsed_s >= 0.0) ||
      !std::isfinite(state.elapsed_s)) {
    fail("trainer state 'x', 'best_x' or 'elapsed_s' not finite");
  }
  started_ = true;
  epoch_ = state.epoch;
  validation_failures_ = state.validation_failures;
  best_validation_cost_ = state.best_validation_cost;
  best_record_ = state.best_record;
  last_x_ = state.x;
  best_x_ = state.best_x;
  summary_.initial_cost = state.initial_cost;
  num_cost_evaluations_ = state.num_cost_evaluations;
  num_gradient_evaluations_ = state.num_gradient_evaluations;
  consecutive_non_finite_ = state.consecutive_non_finite;
  rising_strips_ = state.rising_strips;
  last_strip_validation_cost_ = state.last_strip_validation_cost;
  summary_.record = state.record;
  start_time_ = std::chrono::steady_clock::now() -
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(state.elapsed_s));
  *x = state.x;
  // Checkpoints are taken only at epochs where the run went on (or was interrupted, which the
  // resume undoes), and the options are the checkpoint's: no stopping test can fire here.
  return true;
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
