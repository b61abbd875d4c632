// traingd / traingdm / traingda / traingdx: first steps by hand, the adaptive rules, minima.
#include "propsense/train/gradient_descent.h"

#include <gtest/gtest.h>

#include "train/test_functions.h"

namespace propsense::train {
namespace {

using testing::Quadratic;

TrainingSummary RunGd(DifferentiableFunction& f, GradientDescentVariant variant, Vector* x,
                    int epochs, const GradientDescentOptions& options = {}) {
  StoppingCriteria stopping;
  stopping.max_epochs = epochs;
  return MinimizeGradientDescent(f, variant, options, stopping, x);
}

Vector Gradient(DifferentiableFunction& f, const Vector& x) {
  double cost = 0.0;
  Vector g(x.size());
  f.Evaluate(x, &cost, &g);
  return g;
}

TEST(GradientDescent, FirstTwoStepsFollowEachVariantsMatlabRule) {
  Quadratic f;
  const Vector x0 = Vector::Zero(10);
  const double lr = 0.01, mc = 0.9;
  // traingd: dX = -lr g.
  {
    const Vector x1 = x0 - lr * Gradient(f, x0);
    const Vector x2 = x1 - lr * Gradient(f, x1);
    Vector x = x0;
    RunGd(f, GradientDescentVariant::kPlain, &x, 2);
    EXPECT_LT((x - x2).norm(), 1e-14);
  }
  // traingdm (MATLAB R2012b code): dX = mc dX_prev - (1 - mc) lr g from dX = -lr g(x0), so the
  // first step is -lr g(x0).
  {
    const Vector d1 = -lr * Gradient(f, x0);
    const Vector x1 = x0 + d1;
    const Vector x2 = x1 + mc * d1 - (1.0 - mc) * lr * Gradient(f, x1);
    Vector x = x0;
    RunGd(f, GradientDescentVariant::kMomentum, &x, 2);
    EXPECT_LT((x - x2).norm(), 1e-14);
  }
  // traingdx: the same momentum form, with lr *= 1.05 after each improving step.
  {
    const Vector d1 = -lr * Gradient(f, x0);
    const Vector x1 = x0 + d1;
    const Vector x2 = x1 + mc * d1 - (1.0 - mc) * 1.05 * lr * Gradient(f, x1);
    Vector x = x0;
    const TrainingSummary summary = RunGd(f, GradientDescentVariant::kAdaptiveMomentum, &x, 2);
    EXPECT_LT((x - x2).norm(), 1e-14);
    EXPECT_DOUBLE_EQ(summary.record[1].step, lr);
    EXPECT_DOUBLE_EQ(summary.record[2].step, 1.05 * lr);
  }
}

TEST(GradientDescent, AdaptiveRateRejectsAStepThatRaisesTheCostTooMuch) {
  Quadratic f;
  Vector x = Vector::Zero(10);
  GradientDescentOptions options;
  options.learning_rate = 5.0;  // far beyond 2 / lambda_max: the cost grows
  const TrainingSummary summary = RunGd(f, GradientDescentVariant::kAdaptive, &x, 1, options);
  ASSERT_EQ(summary.epochs, 1);
  EXPECT_EQ(x, Vector::Zero(10));  // rejected
  EXPECT_EQ(summary.record[1].cost, summary.record[0].cost);
  // The next epoch uses lr * lr_dec: run two epochs and look at the second step.
  Vector x2 = Vector::Zero(10);
  const TrainingSummary two = RunGd(f, GradientDescentVariant::kAdaptive, &x2, 2, options);
  EXPECT_DOUBLE_EQ(two.record[2].step, 5.0 * 0.7);
}

TEST(GradientDescent, PlainAndMomentumReachTheQuadraticMinimiser) {
  for (GradientDescentVariant variant :
       {GradientDescentVariant::kPlain, GradientDescentVariant::kMomentum}) {
    Quadratic f;
    Vector x = Vector::Zero(10);
    StoppingCriteria stopping;
    stopping.max_epochs = 20000;
    stopping.min_gradient = 1e-7;
    const TrainingSummary summary =
        MinimizeGradientDescent(f, variant, GradientDescentOptions{}, stopping, &x);
    EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient);
    EXPECT_LT((x - f.minimiser()).norm(), 1e-6);  // |x - x*| <= |g| / lambda_min
  }
}

TEST(GradientDescent, AdaptiveVariantsReachTheRosenbrockMinimum) {
  for (GradientDescentVariant variant :
       {GradientDescentVariant::kAdaptive, GradientDescentVariant::kAdaptiveMomentum}) {
    testing::Rosenbrock f;
    Vector x{{-1.2, 1.0}};
    StoppingCriteria stopping;
    stopping.max_epochs = 30000;
    const TrainingSummary summary =
        MinimizeGradientDescent(f, variant, GradientDescentOptions{}, stopping, &x);
    EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient) << summary.BriefReport();
    EXPECT_LT((x - Vector::Ones(2)).norm(), 1e-3);
  }
}

TEST(GradientDescent, PlainStepIntoANonFiniteRegionStopsAtTheLastGoodIterate) {
  Quadratic f;
  Vector x = Vector::Zero(10);
  GradientDescentOptions options;
  options.learning_rate = 1e200;  // the step overflows the cost
  const TrainingSummary summary = RunGd(f, GradientDescentVariant::kPlain, &x, 10, options);
  EXPECT_EQ(summary.stop_reason, StopReason::kNonFiniteCost);
  EXPECT_EQ(x, Vector::Zero(10));
}

TEST(GradientDescentOptions, BadValuesNameTheField) {
  GradientDescentOptions options;
  options.lr_decrease = 1.2;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("gradient_descent.lr_decrease"), std::string::npos) << error;
}

}  // namespace
}  // namespace propsense::train
