#include "propsense/train/incremental.h"

#include <gtest/gtest.h>

#include <cmath>

namespace propsense::train {
namespace {

// y = sin(pi x) on x in [-1, 1]: 80 evenly spaced training points, 40 validation points between.
struct SineData {
  Matrix x_train, y_train, x_val, y_val;
  SineData() {
    x_train.resize(1, 80);
    y_train.resize(1, 80);
    x_val.resize(1, 40);
    y_val.resize(1, 40);
    for (int k = 0; k < 80; ++k) {
      x_train(0, k) = -1.0 + 2.0 * k / 79.0;
      y_train(0, k) = std::sin(M_PI * x_train(0, k));
    }
    for (int k = 0; k < 40; ++k) {
      x_val(0, k) = -1.0 + 2.0 * (k + 0.5) / 40.0;
      y_val(0, k) = std::sin(M_PI * x_val(0, k));
    }
  }
};

NetworkSpec Spec() {
  NetworkSpec spec;
  spec.num_inputs = 1;
  spec.hidden_sizes = {6};
  spec.num_outputs = 1;
  return spec;
}

Vector InitialWeights(std::uint64_t seed) {
  Vector w;
  InitializationOptions init;
  init.seed = seed;
  InitializeParameters(Spec(), init, &w);
  return w;
}

TEST(TrainIncremental, ReducesTheErrorOfASineRegressionBelowOnePercentOfItsVariance) {
  const SineData data;
  NetworkObjective objective(Spec(), data.x_train, data.y_train);
  Vector x = InitialWeights(3);
  IncrementalOptions options;
  options.learning_rate = 0.05;
  options.momentum = 0.5;
  options.stopping.max_epochs = 400;
  const TrainingSummary s = TrainIncremental(objective, options, &x);
  ASSERT_TRUE(s.usable()) << s.BriefReport();
  EXPECT_EQ(s.stop_reason, StopReason::kMaxEpochs);
  EXPECT_EQ(s.epochs, 400);
  ASSERT_EQ(s.record.size(), 401u);
  // Variance of sin(pi x) on [-1, 1] is 0.5; ask for 1 % of it.
  EXPECT_LT(s.final_cost, 0.005) << s.BriefReport();
  EXPECT_GT(s.initial_cost, 10 * s.final_cost);
  double cost = 0.0;
  ASSERT_TRUE(objective.Evaluate(x, &cost, nullptr));
  EXPECT_DOUBLE_EQ(cost, s.final_cost);
  EXPECT_DOUBLE_EQ(s.record.back().cost, s.final_cost);
}

TEST(TrainIncremental, IsDeterministicGivenTheSeedAndTheOrderDependsOnIt) {
  const SineData data;
  IncrementalOptions options;
  options.learning_rate = 0.05;
  options.stopping.max_epochs = 20;
  auto run = [&](std::uint64_t seed) {
    NetworkObjective objective(Spec(), data.x_train, data.y_train);
    Vector x = InitialWeights(1);
    options.seed = seed;
    TrainIncremental(objective, options, &x);
    return x;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(TrainIncremental, ValidationStopReturnsTheBestValidationWeights) {
  const SineData data;
  NetworkObjective objective(Spec(), data.x_train, data.y_train);
  // Validation targets of the opposite sign: the better the fit, the worse the validation error,
  // so validation failures must accrue and stop the run.
  NetworkObjective validation(Spec(), data.x_val, -data.y_val);
  TrainingHooks hooks;
  hooks.validation_cost = [&](const Eigen::Ref<const Vector>& w) {
    double c = 0.0;
    validation.Evaluate(w, &c, nullptr);
    return c;
  };
  IncrementalOptions options;
  options.learning_rate = 0.05;
  options.stopping.max_epochs = 300;
  options.stopping.max_fail = 3;
  Vector x = InitialWeights(2);
  const TrainingSummary s = TrainIncremental(objective, options, &x, hooks);
  ASSERT_EQ(s.stop_reason, StopReason::kMaxFail) << s.BriefReport();
  {
    EXPECT_EQ(s.record.back().validation_failures, 3);
    EXPECT_LT(s.best_epoch, s.epochs);
    EXPECT_DOUBLE_EQ(hooks.validation_cost(x), s.best_validation_cost);
    EXPECT_DOUBLE_EQ(s.record[static_cast<std::size_t>(s.best_epoch)].validation_cost,
                     s.best_validation_cost);
    for (const EpochRecord& r : s.record) EXPECT_GE(r.validation_cost, s.best_validation_cost);
  }
}

TEST(TrainIncremental, TheEpochHookCanStopTraining) {
  const SineData data;
  NetworkObjective objective(Spec(), data.x_train, data.y_train);
  TrainingHooks hooks;
  int calls = 0;
  hooks.on_epoch = [&](const EpochRecord& r) {
    ++calls;
    return r.epoch < 4;
  };
  Vector x = InitialWeights(1);
  IncrementalOptions options;
  options.learning_rate = 0.01;
  const TrainingSummary s = TrainIncremental(objective, options, &x, hooks);
  EXPECT_EQ(s.stop_reason, StopReason::kUserRequest);
  EXPECT_EQ(s.epochs, 4);
  EXPECT_EQ(calls, 5);  // epochs 0..4
}

TEST(TrainIncremental, InvalidOptionsAreReportedNotRun) {
  const SineData data;
  NetworkObjective objective(Spec(), data.x_train, data.y_train);
  Vector x = InitialWeights(1);
  const Vector x0 = x;
  IncrementalOptions options;
  options.momentum = 1.0;
  const TrainingSummary s = TrainIncremental(objective, options, &x);
  EXPECT_EQ(s.stop_reason, StopReason::kInvalidOptions);
  EXPECT_NE(s.message.find("incremental.momentum"), std::string::npos);
  EXPECT_EQ(x, x0);
}

}  // namespace
}  // namespace propsense::train
