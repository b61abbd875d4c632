#pragma once
// The one epoch driver every trainer uses, once per weight update: fills the EpochRecord
// (time, cost, validation/test cost through the hooks, gradient norm, step/mu/lambda,
// validation failures), applies the stopping tests, fires hooks.on_epoch and, at the end,
// returns the right iterate (best validation when validation stopping is active) and a
// TrainingSummary that names why the run stopped.
//
// Stopping tests, in this order, after every epoch (and at epoch 0):
//   on_epoch returned false -> kUserRequest;  cost <= goal -> kGoal;
//   gradient_norm <= min_gradient -> kMinGradient;  val_fail >= max_fail -> kMaxFail;
//   Prechelt rule (GL/PQ/UP, at strip ends) -> kEarlyStopping;
//   P_k < min_training_progress (at strip ends from epoch k) -> kMinProgress;
//   elapsed > max_time_s -> kMaxTime;  epoch >= max_epochs -> kMaxEpochs;
//   hooks.interrupt raised (from epoch 1) -> kInterrupted.
// With a Prechelt rule the validation cost is measured only at strip ends (epoch % k == 0) and
// the best-validation weights are chosen among those epochs (Prechelt 1998 sec. 2.1).
// Checkpoints: when a checkpoint is due (every hooks.checkpoint_every epochs while the run goes
// on, and at an interrupt) the monitor writes its own state and calls the trainer's state
// writer, then hooks.on_checkpoint. A trainer resumes through Resume instead of Start.
// Validation rule (MATLAB, training-reference §2a): val_fail += 1 when the validation cost rises
// above the best so far, resets to 0 on a new best, and an equal value changes nothing.
#include <chrono>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

// Trainer-specific values of one epoch (NaN when the trainer has no such quantity).
struct EpochValues {
  double step = std::numeric_limits<double>::quiet_NaN();
  double mu = std::numeric_limits<double>::quiet_NaN();
  double lambda = std::numeric_limits<double>::quiet_NaN();
  double effective_parameters = std::numeric_limits<double>::quiet_NaN();  // trainbr gamma
  double sum_squared_weights = std::numeric_limits<double>::quiet_NaN();   // trainbr ssX
};

class EpochMonitor {
 public:
  // min_gradient / max_fail unset in `stopping` take the algorithm's defaults given here.
  EpochMonitor(std::string_view algorithm, const StoppingCriteria& stopping,
               double default_min_gradient, int default_max_fail, const TrainingHooks& hooks);

  // Epoch 0 (the starting point). Returns false when the run must not continue.
  bool Start(const Eigen::Ref<const Vector>& x, double cost, double gradient_norm,
             const EpochValues& values = {});
  // After each weight update (an epoch whose step was rejected is still an epoch: pass the
  // unchanged x and cost). Returns false when the run must stop.
  bool EndEpoch(const Eigen::Ref<const Vector>& x, double cost, double gradient_norm,
                const EpochValues& values = {});
  // Resume at a checkpointed state instead of Start: restores the driver's state and sets *x to
  // the state's iterate. Throws InputError naming the field when the state does not belong to
  // this trainer or has the wrong sizes. Returns false when the run must not continue.
  bool Resume(const TrainerState& state, Vector* x);
  // The trainer's part of a checkpoint; called when a checkpoint is due, after EndEpoch's
  // stopping tests (the trainer's loop-carried variables then hold the next epoch's start).
  void SetStateWriter(std::function<void(TrainerState*)> writer) { state_writer_ = std::move(writer); }
  // Trainer-specific stop (kMuMax, kMinStep, kNonFiniteCost). The first stop wins.
  void Stop(StopReason reason, std::string message = {});
  // For long inner loops (LM's mu loop): true (and stops with kMaxTime) when time is up.
  bool TimeExceeded();

  // Evaluations that fail (false or non-finite) are rejected trial points; after
  // kMaxConsecutiveNonFinite failures in a row the run stops with kNonFiniteCost.
  static constexpr int kMaxConsecutiveNonFinite = 10;
  void NoteEvaluation(bool finite);

  void CountCostEvaluations(int n = 1) { num_cost_evaluations_ += n; }
  void CountGradientEvaluations(int n = 1) { num_gradient_evaluations_ += n; }

  // Writes the returned iterate into *x (best validation iterate when validation stopping is
  // active, else the last recorded iterate) and returns the summary.
  TrainingSummary Finish(Vector* x);

  // Summary of a run that was not started (bad options, wrong function type).
  static TrainingSummary Invalid(std::string_view algorithm, std::string message);

  bool stopped() const { return summary_.stop_reason != StopReason::kNone; }
  int epoch() const { return epoch_; }
  double min_gradient() const { return min_gradient_; }
  int max_fail() const { return max_fail_; }
  double elapsed_s() const;
  const Vector& last_x() const { return last_x_; }

 private:
  bool Record(const Eigen::Ref<const Vector>& x, double cost, double gradient_norm,
              const EpochValues& values);
  // The Prechelt rule at a strip end; true (and the message) when it fires.
  bool PrecheltStops(double validation_cost, std::string* message) const;
  void SaveState(TrainerState* state) const;
  double StripProgress() const;  // P_k(t) of the strip ending at this epoch

  StoppingCriteria stopping_;
  double min_gradient_;
  int max_fail_;
  TrainingHooks hooks_;  // a copy: the monitor may outlive a temporary
  std::chrono::steady_clock::time_point start_time_;
  TrainingSummary summary_;
  int epoch_ = 0;
  int validation_failures_ = 0;
  bool validation_stopping_ = false;
  double best_validation_cost_ = std::numeric_limits<double>::infinity();
  int best_record_ = 0;
  Vector last_x_;
  Vector best_x_;
  int num_cost_evaluations_ = 0;
  int num_gradient_evaluations_ = 0;
  bool started_ = false;
  int consecutive_non_finite_ = 0;
  bool prechelt_ = false;          // a Prechelt rule replaces max_fail
  int rising_strips_ = 0;          // UP_s counter
  double last_strip_validation_cost_ = std::numeric_limits<double>::quiet_NaN();
  std::function<void(TrainerState*)> state_writer_;
  mutable std::vector<double> strip_costs_;  // scratch for StripProgress
};

}  // namespace propsense::train
