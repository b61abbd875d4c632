#include "propsense/train/training.h"

#include <cmath>
#include <sstream>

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
  }
  return "unknown";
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
