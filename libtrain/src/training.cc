#include "propsense/train/training.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "propsense/train/error.h"

namespace propsense::train {

std::string_view ToString(StopReason reason) {
  switch (reason) {
    case StopReason::kNone: return "none";
    case StopReason::kMaxEpochs: return "max_epochs";
    case StopReason::kGoal: return "goal";
    case StopReason::kMinGradient: return "min_gradient";
    case StopReason::kMaxFail: return "max_fail";
    case StopReason::kMaxTime: return "max_time";
    case StopReason::kMuMax: return "mu_max";
    case StopReason::kMinStep: return "min_step";
    case StopReason::kUserRequest: return "user_request";
    case StopReason::kNonFiniteCost: return "non_finite_cost";
    case StopReason::kInvalidOptions: return "invalid_options";
    case StopReason::kEarlyStopping: return "early_stopping";
    case StopReason::kMinProgress: return "min_progress";
    case StopReason::kInterrupted: return "interrupted";
  }
  return "unknown";
}

std::string_view ToString(ValidationRule rule) {
  switch (rule) {
    case ValidationRule::kMaxFail: return "max_fail";
    case ValidationRule::kGeneralizationLoss: return "gl";
    case ValidationRule::kProgressQuotient: return "pq";
    case ValidationRule::kUpStrips: return "up";
  }
  return "unknown";
}

double GeneralizationLoss(double validation_cost, double best_validation_cost) {
  // Prechelt (1998) sec. 2.1: GL(t) = 100 (E_va(t) / E_opt(t) - 1).
  return 100.0 * (validation_cost / best_validation_cost - 1.0);
}

double TrainingProgress(const double* strip_costs, int k) {
  // Prechelt (1998) sec. 2.1: P_k(t) = 1000 (sum_{t'} E_tr(t') / (k min_{t'} E_tr(t')) - 1).
  double sum = 0.0, lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < k; ++i) {
    sum += strip_costs[i];
    lowest = std::min(lowest, strip_costs[i]);
  }
  return 1000.0 * (sum / (static_cast<double>(k) * lowest) - 1.0);
}

namespace {

[[noreturn]] void StateError(const std::string& name, const std::string& what) {
  throw InputError("checkpoint: trainer state '" + name + "' " + what);
}

}  // namespace

double TrainerState::Scalar(const std::string& name) const {
  const auto it = scalars.find(name);
  if (it == scalars.end()) StateError(name, "is missing");
  return it->second;
}

double TrainerState::Scalar(const std::string& name, double lower, double upper) const {
  const double v = Scalar(name);
  if (!(v >= lower && v <= upper)) {
    std::ostringstream what;
    what.precision(17);
    what << "is " << v << ", outside [" << lower << ", " << upper << "]";
    StateError(name, what.str());
  }
  return v;
}

const Vector& TrainerState::VectorOf(const std::string& name, Eigen::Index size) const {
  const auto it = vectors.find(name);
  if (it == vectors.end()) StateError(name, "is missing");
  if (it->second.size() != size) {
    StateError(name, "has " + std::to_string(it->second.size()) + " values, expected " +
                         std::to_string(size));
  }
  return it->second;
}

const Matrix& TrainerState::MatrixOf(const std::string& name, Eigen::Index rows,
                                     Eigen::Index cols) const {
  const auto it = matrices.find(name);
  if (it == matrices.end()) StateError(name, "is missing");
  if (it->second.rows() != rows || it->second.cols() != cols) {
    StateError(name, "is " + std::to_string(it->second.rows()) + " x " +
                         std::to_string(it->second.cols()) + ", expected " +
                         std::to_string(rows) + " x " + std::to_string(cols));
  }
  return it->second;
}

const std::vector<std::int64_t>& TrainerState::IntegersOf(const std::string& name,
                                                          std::size_t size) const {
  const auto it = integers.find(name);
  if (it == integers.end()) StateError(name, "is missing");
  if (it->second.size() != size) {
    StateError(name, "has " + std::to_string(it->second.size()) + " values, expected " +
                         std::to_string(size));
  }
  return it->second;
}

const std::string& TrainerState::Text(const std::string& name) const {
  const auto it = texts.find(name);
  if (it == texts.end()) StateError(name, "is missing");
  return it->second;
}

bool IsUsable(StopReason reason) {
  return reason != StopReason::kNonFiniteCost && reason != StopReason::kInvalidOptions &&
         reason != StopReason::kNone;
}

bool StoppingCriteria::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (max_epochs < 0) return fail("stopping.max_epochs must be >= 0, got " + std::to_string(max_epochs));
  if (!(goal >= 0.0)) return fail("stopping.goal must be >= 0");
  if (!(max_time_s > 0.0)) return fail("stopping.max_time_s must be > 0");
  if (min_gradient && !(*min_gradient >= 0.0)) return fail("stopping.min_gradient must be >= 0");
  if (max_fail && *max_fail < 0) return fail("stopping.max_fail must be >= 0");
  if (strip_length < 1) return fail("stopping.strip_length must be >= 1, got " + std::to_string(strip_length));
  if (validation_rule == ValidationRule::kGeneralizationLoss ||
      validation_rule == ValidationRule::kProgressQuotient) {
    if (!(rule_alpha > 0.0) || !std::isfinite(rule_alpha)) {
      return fail("stopping.rule_alpha must be finite and > 0");
    }
  }
  if (validation_rule == ValidationRule::kUpStrips && rule_strips < 1) {
    return fail("stopping.rule_strips must be >= 1, got " + std::to_string(rule_strips));
  }
  if (!(min_training_progress >= 0.0) || !std::isfinite(min_training_progress)) {
    return fail("stopping.min_training_progress must be finite and >= 0");
  }
  return true;
}

std::string TrainingSummary::BriefReport() const {
  std::ostringstream out;
  out << algorithm << ": " << ToString(stop_reason) << " after " << epochs << " epochs ("
      << training_time_s << " s); cost " << initial_cost << " -> " << final_cost;
  if (!std::isnan(best_validation_cost)) {
    out << "; best validation " << best_validation_cost << " at epoch " << best_epoch;
  }
  if (!message.empty()) out << "; " << message;
  return out.str();
}

}  // namespace propsense::train
