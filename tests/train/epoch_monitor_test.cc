// The shared epoch driver on its own: validation rule, best-iterate restore, stop order.
#include "propsense/train/epoch_monitor.h"
#include "propsense/train/error.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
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


// Prechelt (1998) sec. 2.1 on a made-up error sequence: training error E_tr(t) = 1 / (t + 1),
// validation error at the strip ends (k = 5) 1.0, 0.8, 0.7, 0.72, 0.75, 0.9 at t = 0 ... 25.
// By hand: E_opt = 0.7 from t = 10; GL(15) = 100 (0.72 / 0.7 - 1) = 2.857, GL(20) = 7.143,
// GL(25) = 28.57; P_5(15) = 1000 ((1/12 + ... + 1/16) / (5 / 16) - 1) = 154.73, P_5(20) = 111.44,
// P_5(25) = 87.12.
struct PrecheltRun {
  TrainingSummary summary;
  Vector x;
  std::vector<int> validated_epochs;
};

PrecheltRun RunPrechelt(const StoppingCriteria& stopping) {
  const std::vector<double> strip_validation = {1.0, 0.8, 0.7, 0.72, 0.75, 0.9, 1.2};
  PrecheltRun run;
  TrainingHooks hooks;
  hooks.validation_cost = [&](const Eigen::Ref<const Vector>& x) {
    const int epoch = static_cast<int>(x[0]);
    run.validated_epochs.push_back(epoch);
    return epoch % 5 == 0 ? strip_validation[static_cast<std::size_t>(epoch / 5)] : 99.0;
  };
  EpochMonitor monitor("test", stopping, 0.0, 6, hooks);
  const auto cost = [](int t) { return 1.0 / (t + 1.0); };
  if (monitor.Start(At(0.0), cost(0), 1.0)) {
    int epoch = 1;
    while (epoch <= 30 && monitor.EndEpoch(At(epoch), cost(epoch), 1.0)) ++epoch;
  }
  run.summary = monitor.Finish(&run.x);
  return run;
}

TEST(PrecheltCriteria, GeneralizationLossAndTrainingProgressMatchHandValues) {
  EXPECT_NEAR(GeneralizationLoss(0.72, 0.7), 2.857142857142857, 1e-12);
  EXPECT_NEAR(GeneralizationLoss(0.75, 0.7), 7.142857142857143, 1e-12);
  EXPECT_DOUBLE_EQ(GeneralizationLoss(0.7, 0.7), 0.0);
  const double strip[5] = {1.0 / 12, 1.0 / 13, 1.0 / 14, 1.0 / 15, 1.0 / 16};
  // 1000 (sum / (5 min) - 1) with sum = 0.3592948717948718 and min = 1/16.
  EXPECT_NEAR(TrainingProgress(strip, 5), 154.72527472527474, 1e-9);
  const double flat[3] = {2.0, 2.0, 2.0};
  EXPECT_DOUBLE_EQ(TrainingProgress(flat, 3), 0.0);
}

TEST(PrecheltCriteria, GlStopsAtTheFirstStripEndAboveAlphaAndKeepsTheBestStripWeights) {
  StoppingCriteria stopping;
  stopping.validation_rule = ValidationRule::kGeneralizationLoss;
  stopping.rule_alpha = 5.0;  // GL(15) = 2.86 <= 5 < GL(20) = 7.14
  const PrecheltRun run = RunPrechelt(stopping);
  EXPECT_EQ(run.summary.stop_reason, StopReason::kEarlyStopping);
  EXPECT_EQ(run.summary.epochs, 20);
  EXPECT_EQ(run.summary.best_epoch, 10);
  EXPECT_DOUBLE_EQ(run.x[0], 10.0);
  EXPECT_DOUBLE_EQ(run.summary.best_validation_cost, 0.7);
  // Validation measured at the strip ends only.
  EXPECT_EQ(run.validated_epochs, (std::vector<int>{0, 5, 10, 15, 20}));
  EXPECT_TRUE(std::isnan(run.summary.record[7].validation_cost));
  stopping.rule_alpha = 2.0;  // GL(15) = 2.86 > 2
  EXPECT_EQ(RunPrechelt(stopping).summary.epochs, 15);
}

TEST(PrecheltCriteria, PqComparesTheLossWithTheTrainingProgress) {
  StoppingCriteria stopping;
  stopping.validation_rule = ValidationRule::kProgressQuotient;
  // GL / P_5: 2.857 / 154.73 = 0.01847 at 15, 7.143 / 111.44 = 0.06409 at 20.
  stopping.rule_alpha = 0.02;
  EXPECT_EQ(RunPrechelt(stopping).summary.epochs, 20);
  stopping.rule_alpha = 0.018;
  EXPECT_EQ(RunPrechelt(stopping).summary.epochs, 15);
  stopping.rule_alpha = 0.1;  // 28.57 / 87.12 = 0.328 at 25
  const PrecheltRun run = RunPrechelt(stopping);
  EXPECT_EQ(run.summary.epochs, 25);
  EXPECT_EQ(run.summary.best_epoch, 10);
}

TEST(PrecheltCriteria, UpCountsSuccessiveRisingStrips) {
  StoppingCriteria stopping;
  stopping.validation_rule = ValidationRule::kUpStrips;
  stopping.rule_strips = 1;  // 0.72 > 0.7 at 15
  EXPECT_EQ(RunPrechelt(stopping).summary.epochs, 15);
  stopping.rule_strips = 2;  // and 0.75 > 0.72 at 20
  EXPECT_EQ(RunPrechelt(stopping).summary.epochs, 20);
  stopping.rule_strips = 3;  // and 0.9 > 0.75 at 25
  EXPECT_EQ(RunPrechelt(stopping).summary.epochs, 25);
  stopping.strip_length = 3;  // strip ends 3, 6, ...: the made-up values are not all rises
  stopping.rule_strips = 1;
  const PrecheltRun run = RunPrechelt(stopping);
  // E_va(0) = 1.0, E_va(3) = 99 > 1.0: the first strip end rises.
  EXPECT_EQ(run.summary.epochs, 3);
}

TEST(PrecheltCriteria, MinTrainingProgressStopsWhenPkFallsBelowIt) {
  StoppingCriteria stopping;
  stopping.max_fail = 0;
  stopping.min_training_progress = 100.0;  // P_5(20) = 111.4, P_5(25) = 87.1
  const PrecheltRun run = RunPrechelt(stopping);
  EXPECT_EQ(run.summary.stop_reason, StopReason::kMinProgress);
  EXPECT_EQ(run.summary.epochs, 25);
}

TEST(PrecheltCriteria, BadRuleParametersAreNamed) {
  StoppingCriteria stopping;
  stopping.validation_rule = ValidationRule::kGeneralizationLoss;
  stopping.rule_alpha = 0.0;
  std::string error;
  EXPECT_FALSE(stopping.IsValid(&error));
  EXPECT_NE(error.find("rule_alpha"), std::string::npos);
  stopping = StoppingCriteria();
  stopping.strip_length = 0;
  EXPECT_FALSE(stopping.IsValid(&error));
  EXPECT_NE(error.find("strip_length"), std::string::npos);
}

TEST(EpochMonitor, AnInterruptStopsAfterTheOtherTestsAndHandsOverTheState) {
  std::atomic<bool> interrupt{false};
  std::vector<TrainerState> states;
  TrainingHooks hooks;
  hooks.interrupt = &interrupt;
  hooks.checkpoint_every = 4;
  hooks.on_checkpoint = [&](const TrainerState& s) { states.push_back(s); };
  hooks.on_epoch = [&](const EpochRecord& r) {
    if (r.epoch == 6) interrupt = true;
    return true;
  };
  StoppingCriteria stopping;
  EpochMonitor monitor("test", stopping, 0.0, 6, hooks);
  double carried = 0.0;
  monitor.SetStateWriter([&](TrainerState* s) { s->scalars["carried"] = carried; });
  ASSERT_TRUE(monitor.Start(At(0.0), 20.0, 1.0));
  int epoch = 1;
  while (monitor.EndEpoch(At(epoch), 20.0 - epoch, 1.0)) carried = ++epoch;
  Vector x;
  const TrainingSummary summary = monitor.Finish(&x);
  EXPECT_EQ(summary.stop_reason, StopReason::kInterrupted);
  EXPECT_EQ(summary.epochs, 6);
  ASSERT_EQ(states.size(), 2u);  // the periodic one at epoch 4, the interrupt at 6
  EXPECT_EQ(states[0].epoch, 4);
  EXPECT_EQ(states[1].epoch, 6);
  EXPECT_EQ(states[1].record.size(), 7u);
  EXPECT_DOUBLE_EQ(states[1].x[0], 6.0);
  EXPECT_DOUBLE_EQ(states[1].Scalar("carried"), 6.0);  // the trainer's values at epoch end

  // Resuming continues the epoch count, the record and the stopping tests.
  TrainingHooks plain;
  StoppingCriteria ten;
  ten.max_epochs = 10;
  EpochMonitor resumed("test", ten, 0.0, 6, plain);
  Vector y(2);
  ASSERT_TRUE(resumed.Resume(states[1], &y));
  EXPECT_DOUBLE_EQ(y[0], 6.0);
  epoch = 7;
  while (resumed.EndEpoch(At(epoch), 20.0 - epoch, 1.0)) ++epoch;
  const TrainingSummary after = resumed.Finish(&y);
  EXPECT_EQ(after.stop_reason, StopReason::kMaxEpochs);
  EXPECT_EQ(after.epochs, 10);
  ASSERT_EQ(after.record.size(), 11u);
  EXPECT_DOUBLE_EQ(after.record[3].cost, 17.0);

  // A state of another trainer, or with another number of weights, is refused by name.
  EpochMonitor other("trainlm", ten, 0.0, 6, plain);
  EXPECT_THROW(other.Resume(states[1], &y), InputError);
  EpochMonitor wrong_size("test", ten, 0.0, 6, plain);
  Vector z(3);
  try {
    wrong_size.Resume(states[1], &z);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace propsense::train
