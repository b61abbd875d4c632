#pragma once
// The stopping criteria, per-epoch record, hooks and summary shared by every trainer.
// "Epoch" is one weight update of a batch method (one pass over the training data).
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "propsense/train/objective.h"

namespace propsense::train {

enum class StopReason {
  kNone,             // still running
  kMaxEpochs,        // "Maximum epoch reached."
  kGoal,             // "Performance goal met."
  kMinGradient,      // "Minimum gradient reached."
  kMaxFail,          // "Validation stop." (best-validation weights restored)
  kMaxTime,          // "Maximum time elapsed."
  kMuMax,            // LM/BR: "Maximum MU reached."
  kMinStep,          // line search returned a zero step
  kUserRequest,      // a hook asked to stop
  kNonFiniteCost,    // cost or gradient not finite at the starting point or beyond recovery
  kInvalidOptions,   // IsValid failed; nothing was run
};
std::string_view ToString(StopReason reason);
// true for the reasons that leave a usable solution (everything but the last two).
bool IsUsable(StopReason reason);

struct StoppingCriteria {
  int max_epochs = 1000;
  double goal = 0.0;                                           // stop when cost <= goal
  double max_time_s = std::numeric_limits<double>::infinity();
  // Unset: the algorithm's MATLAB default (1e-10 CG family, 1e-6 SCG/BFGS, 1e-7 LM/BR, 1e-5
  // GD/RPROP).
  std::optional<double> min_gradient;
  // Validation checks: stop after max_fail consecutive epochs whose validation cost rose above
  // the best; 0 disables validation stopping. Unset: 6 (0 for Bayesian regularisation).
  std::optional<int> max_fail;
  bool IsValid(std::string* error) const;
};

struct EpochRecord {
  int epoch = 0;             // 0 = the initial point
  double time_s = 0.0;       // since training started
  double cost = 0.0;         // training performance
  double validation_cost = std::numeric_limits<double>::quiet_NaN();
  double test_cost = std::numeric_limits<double>::quiet_NaN();
  double gradient_norm = 0.0;
  double step = std::numeric_limits<double>::quiet_NaN();    // step length / learning rate
  double mu = std::numeric_limits<double>::quiet_NaN();      // LM/BR damping
  double lambda = std::numeric_limits<double>::quiet_NaN();  // SCG scale
  // trainbr: effective number of parameters gamma (MATLAB tr.gamk) and sum of squared
  // weights (tr.ssX); NaN for other trainers.
  double effective_parameters = std::numeric_limits<double>::quiet_NaN();
  double sum_squared_weights = std::numeric_limits<double>::quiet_NaN();
  int validation_failures = 0;
};

struct TrainingHooks {
  // Costs of held-out data at x; empty when there is no such set.
  std::function<double(const Eigen::Ref<const Vector>& x)> validation_cost;
  std::function<double(const Eigen::Ref<const Vector>& x)> test_cost;
  // Fired once per epoch (and once for epoch 0) after the record is filled; return false to
  // stop with kUserRequest. Progress display and record writers hang here.
  std::function<bool(const EpochRecord&)> on_epoch;
};

struct TrainingSummary {
  StopReason stop_reason = StopReason::kNone;
  std::string message;          // human-readable: why it stopped, or what was invalid
  std::string algorithm;        // e.g. "trainscg"
  int epochs = 0;               // weight updates done
  int best_epoch = 0;           // epoch whose weights were returned
  double training_time_s = 0.0;
  double initial_cost = std::numeric_limits<double>::quiet_NaN();
  double final_cost = std::numeric_limits<double>::quiet_NaN();  // at the returned x
  double best_validation_cost = std::numeric_limits<double>::quiet_NaN();
  double test_cost_at_best = std::numeric_limits<double>::quiet_NaN();
  int num_cost_evaluations = 0;
  int num_gradient_evaluations = 0;
  // trainbr: gamma (effective number of parameters) and ssX at the returned x; NaN otherwise.
  double effective_parameters = std::numeric_limits<double>::quiet_NaN();
  double sum_squared_weights = std::numeric_limits<double>::quiet_NaN();
  std::vector<EpochRecord> record;  // record[0] is the initial point
  bool usable() const { return IsUsable(stop_reason); }
  std::string BriefReport() const;
};

}  // namespace propsense::train
