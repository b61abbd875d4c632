#pragma once
// The stopping criteria, per-epoch record, hooks and summary shared by every trainer.
// "Epoch" is one weight update of a batch method (one pass over the training data).
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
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
  kEarlyStopping,    // a Prechelt criterion (GL, PQ, UP) fired (best-validation weights restored)
  kMinProgress,      // Prechelt's training progress P_k fell below min_training_progress
  kInterrupted,      // TrainingHooks::interrupt was raised (SIGINT/SIGTERM); the state can resume
};
std::string_view ToString(StopReason reason);
// true for the reasons that leave a usable solution (everything but the last two).
bool IsUsable(StopReason reason);

// Which validation rule stops training (the best-validation weights are returned by all).
enum class ValidationRule {
  kMaxFail,              // MATLAB: val_fail >= max_fail, validation checked every epoch
  // Prechelt (1998), "Early stopping -- but when?", Neural Networks: Tricks of the Trade,
  // LNCS 1524, sec. 2.1; validation checked at the end of every strip of strip_length epochs:
  kGeneralizationLoss,   // GL_alpha: stop when GL(t) > alpha
  kProgressQuotient,     // PQ_alpha: stop when GL(t) / P_k(t) > alpha
  kUpStrips,             // UP_s: stop when the validation error rose in s successive strips
};
std::string_view ToString(ValidationRule rule);  // "max_fail" "gl" "pq" "up"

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
  // Prechelt's criteria replace max_fail when validation_rule is not kMaxFail; the validation
  // cost is then measured at the strip ends only (epoch 0, k, 2k, ...; Prechelt 1998 sec. 2.1).
  ValidationRule validation_rule = ValidationRule::kMaxFail;
  double rule_alpha = 5.0;  // GL_alpha, PQ_alpha
  int rule_strips = 1;      // s of UP_s
  int strip_length = 5;     // k, epochs per training strip (Prechelt's default 5)
  // Prechelt (1994, Proben1 TR 21/94, sec. 3.3): stop at a strip end where the training
  // progress P_k(t) falls below this (0.1 in his protocol); 0 disables. Any validation rule.
  double min_training_progress = 0.0;
  bool IsValid(std::string* error) const;
};

// Prechelt (1998) sec. 2.1, eq. for GL: GL(t) = 100 (E_va(t) / E_opt(t) - 1), E_opt the lowest
// validation error up to t.
double GeneralizationLoss(double validation_cost, double best_validation_cost);
// Prechelt (1998) sec. 2.1: P_k(t) = 1000 (sum of E_tr over the strip / (k min E_tr over the
// strip) - 1) for the k training errors of the strip ending at t.
double TrainingProgress(const double* strip_costs, int k);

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

// The whole state of one trainer between two epochs, for checkpoint and resume
// (checkpoint.h writes and reads it). The epoch driver's part is in the named members; the
// algorithm's own state (SCG lambda and direction, LM mu, RPROP steps, BFGS matrix, RNG, ...)
// goes into the maps under the names each trainer chooses.
struct TrainerState {
  std::string algorithm;  // MatlabName of the trainer that wrote it
  // Epoch driver (epoch_monitor.h).
  int epoch = 0;
  int validation_failures = 0;
  double best_validation_cost = std::numeric_limits<double>::infinity();
  int best_record = 0;
  Vector x, best_x;
  double elapsed_s = 0.0;
  double initial_cost = 0.0;
  int num_cost_evaluations = 0;
  int num_gradient_evaluations = 0;
  int consecutive_non_finite = 0;
  int rising_strips = 0;  // UP_s: strips in a row whose validation error rose
  double last_strip_validation_cost = std::numeric_limits<double>::quiet_NaN();
  std::vector<EpochRecord> record;
  // The algorithm's own state.
  std::map<std::string, double> scalars;
  std::map<std::string, Vector> vectors;
  std::map<std::string, Matrix> matrices;
  std::map<std::string, std::vector<std::int64_t>> integers;
  std::map<std::string, std::string> texts;
  // Accessors for a resume: throw InputError "checkpoint: trainer state '<name>' ..." when the
  // value is missing or has the wrong size.
  double Scalar(const std::string& name) const;
  // The same, and inside [lower, upper] (a hostile file must not, e.g., give LM a mu <= 0).
  double Scalar(const std::string& name, double lower, double upper) const;
  const Vector& VectorOf(const std::string& name, Eigen::Index size) const;
  const Matrix& MatrixOf(const std::string& name, Eigen::Index rows, Eigen::Index cols) const;
  const std::vector<std::int64_t>& IntegersOf(const std::string& name, std::size_t size) const;
  const std::string& Text(const std::string& name) const;
};

struct TrainingHooks {
  // Costs of held-out data at x; empty when there is no such set.
  std::function<double(const Eigen::Ref<const Vector>& x)> validation_cost;
  std::function<double(const Eigen::Ref<const Vector>& x)> test_cost;
  // Fired once per epoch (and once for epoch 0) after the record is filled; return false to
  // stop with kUserRequest. Progress display and record writers hang here.
  std::function<bool(const EpochRecord&)> on_epoch;
  // Checkpoint and resume. When `interrupt` becomes true the run stops at the next epoch end
  // (from epoch 1 on, after every other stopping test) with kInterrupted, and on_checkpoint
  // receives the state; on_checkpoint also fires every checkpoint_every epochs (0: never) at
  // epochs where the run goes on.
  const std::atomic<bool>* interrupt = nullptr;
  int checkpoint_every = 0;
  std::function<void(const TrainerState&)> on_checkpoint;
  // Resume from this state (written by the same trainer with the same options) instead of
  // starting at *x: the run continues with epoch state->epoch + 1 and ends where the
  // uninterrupted run ends, bit for bit (L-BFGS: see lbfgs.h).
  const TrainerState* resume = nullptr;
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
