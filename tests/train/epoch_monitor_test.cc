// The shared epoch driver on its own: validation rule, best-iterate restore, stop order.
#include "propsense/train/epoch_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace propsense::train {
namespace {

Vector At(double value) { return Vector::Constant(2, value); }

TEST(EpochMonitor, CountsRisesAboveTheBestResetsOnANewBestAndIgnoresEqualValues) {
  const std::vector<double> validation = {3.0, 2.0, 2.0, 2.5, 2.0, 1.5, 1.6, 1.7, 1.5, 1.8};
  size_t call = 0;
  TrainingHooks hooks;
  hooks.validation_cost = [&](const Eigen::Ref<const Vector>&) { return validation[call++]; };
  StoppingCriteria stopping;
  stopping.max_fail = 3;
  EpochMonitor monitor("test", stopping, 0.0, 6, hooks);
  ASSERT_TRUE(monitor.Start(At(0.0), 10.0, 1.0));
  int epoch = 1;
  while (monitor.EndEpoch(At(epoch), 10.0 - epoch, 1.0)) ++epoch;
  Vector x;
  const TrainingSummary summary = monitor.Finish(&x);
  // Failures: 0 0 0(equal) 1 1(equal) 0(new best) 1 2 2(equal) 3 -> stop at epoch 9.
  const std::vector<int> expected = {0, 0, 0, 1, 1, 0, 1, 2, 2, 3};
  ASSERT_EQ(summary.record.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(summary.record[k].validation_failures, expected[k]) << "epoch " << k;
  }
  EXPECT_EQ(summary.stop_reason, StopReason::kMaxFail);
  EXPECT_EQ(summary.epochs, 9);
  EXPECT_EQ(summary.best_epoch, 5);
  EXPECT_EQ(x, At(5.0));
  EXPECT_EQ(summary.final_cost, 5.0);
  EXPECT_EQ(summary.best_validation_cost, 1.5);
}

TEST(EpochMonitor, MaxFailZeroRecordsValidationButReturnsTheLastIterate) {
  TrainingHooks hooks;
  int call = 0;
  hooks.validation_cost = [&](const Eigen::Ref<const Vector>&) { return 1.0 + call++; };
  StoppingCriteria stopping;
  stopping.max_epochs = 8;
  EpochMonitor monitor("test", stopping, 0.0, 0, hooks);
  monitor.Start(At(0.0), 10.0, 1.0);
  int epoch = 1;
  while (monitor.EndEpoch(At(epoch), 10.0, 1.0)) ++epoch;
  Vector x;
  const TrainingSummary summary = monitor.Finish(&x);
  EXPECT_EQ(summary.stop_reason, StopReason::kMaxEpochs);
  EXPECT_EQ(x, At(8.0));
  EXPECT_EQ(summary.record.back().validation_failures, 8);
  EXPECT_EQ(summary.best_epoch, 8);
}

TEST(EpochMonitor, ANanValidationCostCountsAsARise) {
  TrainingHooks hooks;
  int call = 0;
  hooks.validation_cost = [&](const Eigen::Ref<const Vector>&) {
    return call++ == 0 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  };
  StoppingCriteria stopping;
  stopping.max_fail = 2;
  EpochMonitor monitor("test", stopping, 0.0, 6, hooks);
  monitor.Start(At(0.0), 10.0, 1.0);
  EXPECT_TRUE(monitor.EndEpoch(At(1.0), 9.0, 1.0));
  EXPECT_FALSE(monitor.EndEpoch(At(2.0), 8.0, 1.0));
  Vector x;
  EXPECT_EQ(monitor.Finish(&x).stop_reason, StopReason::kMaxFail);
  EXPECT_EQ(x, At(0.0));
}

TEST(EpochMonitor, AppliesUserGoalGradientFailTimeEpochsInThatOrder) {
  TrainingHooks hooks;
  hooks.on_epoch = [](const EpochRecord&) { return false; };
  StoppingCriteria stopping;
  stopping.goal = 100.0;
  {
    EpochMonitor monitor("test", stopping, 1.0, 6, hooks);
    EXPECT_FALSE(monitor.Start(At(0.0), 1.0, 0.0));
    Vector x;
    EXPECT_EQ(monitor.Finish(&x).stop_reason, StopReason::kUserRequest);
  }
  {
    EpochMonitor monitor("test", stopping, 1.0, 6, TrainingHooks{});
    EXPECT_FALSE(monitor.Start(At(0.0), 1.0, 0.0));  // goal and min_gradient both met
    Vector x;
    EXPECT_EQ(monitor.Finish(&x).stop_reason, StopReason::kGoal);
  }
  stopping.goal = 0.0;
  {
    EpochMonitor monitor("test", stopping, 1.0, 6, TrainingHooks{});
    EXPECT_FALSE(monitor.Start(At(0.0), 1.0, 1.0));  // |g| <= min_gradient
    Vector x;
    const TrainingSummary summary = monitor.Finish(&x);
    EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient);
    EXPECT_EQ(summary.message, "Minimum gradient reached.");
  }
  stopping.max_epochs = 0;
  {
    EpochMonitor monitor("test", stopping, 0.0, 6, TrainingHooks{});
    EXPECT_FALSE(monitor.Start(At(0.0), 1.0, 1.0));
    Vector x;
    EXPECT_EQ(monitor.Finish(&x).stop_reason, StopReason::kMaxEpochs);
  }
}

TEST(EpochMonitor, TheFirstStopWinsAndANonFiniteEpochIsNotRecorded) {
  EpochMonitor monitor("test", StoppingCriteria{}, 0.0, 6, TrainingHooks{});
  monitor.Start(At(0.0), 1.0, 1.0);
  monitor.EndEpoch(At(1.0), 0.5, 1.0);
  EXPECT_FALSE(monitor.EndEpoch(At(2.0), std::numeric_limits<double>::infinity(), 1.0));
  monitor.Stop(StopReason::kMuMax);
  Vector x;
  const TrainingSummary summary = monitor.Finish(&x);
  EXPECT_EQ(summary.stop_reason, StopReason::kNonFiniteCost);
  EXPECT_EQ(summary.epochs, 1);
  EXPECT_EQ(x, At(1.0));
  EXPECT_EQ(summary.final_cost, 0.5);
}

TEST(EpochMonitor, StopsAfterTooManyNonFiniteEvaluationsInARow) {
  EpochMonitor monitor("test", StoppingCriteria{}, 0.0, 6, TrainingHooks{});
  monitor.Start(At(0.0), 1.0, 1.0);
  for (int i = 0; i < EpochMonitor::kMaxConsecutiveNonFinite - 1; ++i) monitor.NoteEvaluation(false);
  monitor.NoteEvaluation(true);
  for (int i = 0; i < EpochMonitor::kMaxConsecutiveNonFinite - 1; ++i) monitor.NoteEvaluation(false);
  EXPECT_FALSE(monitor.stopped());
  monitor.NoteEvaluation(false);
  EXPECT_TRUE(monitor.stopped());
  Vector x;
  EXPECT_EQ(monitor.Finish(&x).stop_reason, StopReason::kNonFiniteCost);
}

TEST(EpochMonitor, RecordsTheTrainerValuesAndTheTestCost) {
  TrainingHooks hooks;
  hooks.test_cost = [](const Eigen::Ref<const Vector>& x) { return x.sum(); };
  EpochMonitor monitor("trainlm", StoppingCriteria{}, 0.0, 6, hooks);
  EpochValues values;
  values.mu = 1e-3;
  values.step = 0.5;
  values.lambda = 2.0;
  monitor.Start(At(1.0), 4.0, 3.0, values);
  monitor.CountCostEvaluations(3);
  monitor.CountGradientEvaluations(2);
  Vector x;
  monitor.Stop(StopReason::kUserRequest);
  const TrainingSummary summary = monitor.Finish(&x);
  ASSERT_EQ(summary.record.size(), 1u);
  const EpochRecord& r = summary.record[0];
  EXPECT_EQ(r.mu, 1e-3);
  EXPECT_EQ(r.step, 0.5);
  EXPECT_EQ(r.lambda, 2.0);
  EXPECT_EQ(r.cost, 4.0);
  EXPECT_EQ(r.gradient_norm, 3.0);
  EXPECT_EQ(r.test_cost, 2.0);
  EXPECT_TRUE(std::isnan(r.validation_cost));
  EXPECT_GE(r.time_s, 0.0);
  EXPECT_EQ(summary.algorithm, "trainlm");
  EXPECT_EQ(summary.num_cost_evaluations, 3);
  EXPECT_EQ(summary.num_gradient_evaluations, 2);
  EXPECT_EQ(summary.test_cost_at_best, 2.0);
  EXPECT_EQ(summary.initial_cost, 4.0);
}

TEST(EpochMonitor, InvalidSummaryCarriesTheMessage) {
  const TrainingSummary summary = EpochMonitor::Invalid("trainscg", "scg.sigma must be > 0");
  EXPECT_EQ(summary.stop_reason, StopReason::kInvalidOptions);
  EXPECT_EQ(summary.message, "scg.sigma must be > 0");
  EXPECT_FALSE(summary.usable());
}

}  // namespace
}  // namespace propsense::train
