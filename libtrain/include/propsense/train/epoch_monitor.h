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
//   elapsed > max_time_s -> kMaxTime;  epoch >= max_epochs -> kMaxEpochs.
// Validation rule (MATLAB, training-reference §2a): val_fail += 1 when the validation cost rises
// above the best so far, resets to 0 on a new best, and an equal value changes nothing.
#include <chrono>
#include <limits>
#include <string>
#include <string_view>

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
};

}  // namespace propsense::train
