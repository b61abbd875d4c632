// trainrp and iRPROP-: step-size rules by hand, Proben1 presets, minima.
#include "propsense/train/rprop.h"

#include <gtest/gtest.h>

#include "train/test_functions.h"

namespace propsense::train {
namespace {

// f = (x1 - 1)^2 + (x2 - 0.05)^2: from 0 with Delta0 = 0.07 the second weight overshoots.
class Separable : public DifferentiableFunction {
 public:
  Eigen::Index num_parameters() const override { return 2; }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    const Vector d = x - Vector{{1.0, 0.05}};
    *cost = d.squaredNorm();
    if (gradient) *gradient = 2.0 * d;
    return true;
  }
};

Vector RunEpochs(RpropOptions options, int epochs) {
  Separable f;
  Vector x = Vector::Zero(2);
  StoppingCriteria stopping;
  stopping.max_epochs = epochs;
  MinimizeRprop(f, options, stopping, &x);
  return x;
}

TEST(Rprop, MatlabVariantGrowsKeptSignsAndShrinksFlippedOnes) {
  RpropOptions options;
  // MATLAB R2012b starts with gX_old = gX: the first step is already 0.07 * 1.2 = 0.084.
  EXPECT_EQ(RunEpochs(options, 1), (Vector{{0.084, 0.084}}));
  // Epoch 2: weight 1 keeps its sign, Delta = 0.084 * 1.2; weight 2 flipped, Delta = 0.042 and
  // the step is taken with the new sign.
  const Vector x2 = RunEpochs(options, 2);
  EXPECT_NEAR(x2[0], 0.084 + 0.1008, 1e-15);
  EXPECT_NEAR(x2[1], 0.084 - 0.042, 1e-15);
}

// Riedmiller & Braun (1993) start from g_prev = 0: the first step is Delta0 itself, and the
// second grows or shrinks it once.
TEST(Rprop, RiedmillerFirstStepIsDeltaZero) {
  RpropOptions options;
  options.previous_gradient_starts_as_gradient = false;
  EXPECT_EQ(RunEpochs(options, 1), (Vector{{0.07, 0.07}}));
  const Vector x2 = RunEpochs(options, 2);
  EXPECT_NEAR(x2[0], 0.07 + 0.084, 1e-15);
  EXPECT_NEAR(x2[1], 0.07 - 0.035, 1e-15);
}

TEST(Rprop, IRpropMinusSkipsAWeightWhoseGradientFlipped) {
  RpropOptions options;
  options.variant = RpropVariant::kIRpropMinus;
  const Vector x2 = RunEpochs(options, 2);
  EXPECT_NEAR(x2[0], 0.154, 1e-15);
  EXPECT_NEAR(x2[1], 0.07, 1e-15);  // no move on the flip
  // Epoch 3: the stored gradient was zeroed, so Delta2 = 0.035 is used unchanged.
  const Vector x3 = RunEpochs(options, 3);
  EXPECT_NEAR(x3[1], 0.07 - 0.035, 1e-15);
  EXPECT_NEAR(x3[0], 0.154 + 0.07 * 1.2 * 1.2, 1e-15);
}

TEST(Rprop, Proben1PresetsMatchPrecheltAndDrawDeltaZeroReproducibly) {
  const RpropOptions linear = RpropOptions::Proben1Linear();
  const RpropOptions mlp = RpropOptions::Proben1Mlp();
  EXPECT_EQ(linear.delta_increase, 1.2);
  EXPECT_EQ(mlp.delta_increase, 1.1);
  EXPECT_EQ(mlp.delta_decrease, 0.5);
  EXPECT_EQ(mlp.delta_max, 50.0);
  EXPECT_EQ(mlp.delta_min, 0.0);
  EXPECT_TRUE(linear.IsValid(nullptr));
  EXPECT_TRUE(mlp.IsValid(nullptr));
  // Prechelt's RPROP is Riedmiller & Braun's: the first step is the drawn Delta0.
  EXPECT_FALSE(linear.previous_gradient_starts_as_gradient);
  EXPECT_FALSE(mlp.previous_gradient_starts_as_gradient);
  const Vector first = RunEpochs(mlp, 1);
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_GE(std::abs(first[i]), 0.05);
    EXPECT_LE(std::abs(first[i]), 0.2);
  }
  EXPECT_EQ(RunEpochs(mlp, 1), first);
  RpropOptions other_seed = mlp;
  other_seed.seed = 7;
  EXPECT_NE(RunEpochs(other_seed, 1), first);
}

TEST(Rprop, BothVariantsReachTheRosenbrockAndQuadraticMinima) {
  for (RpropVariant variant : {RpropVariant::kMatlab, RpropVariant::kIRpropMinus}) {
    RpropOptions options;
    options.variant = variant;
    StoppingCriteria stopping;
    stopping.max_epochs = 50000;
    testing::Rosenbrock rosenbrock;
    Vector x{{-1.2, 1.0}};
    TrainingSummary summary = MinimizeRprop(rosenbrock, options, stopping, &x);
    EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient) << summary.BriefReport();
    EXPECT_LT((x - Vector::Ones(2)).norm(), 1e-3);
    testing::Quadratic quadratic;
    Vector y = Vector::Zero(10);
    summary = MinimizeRprop(quadratic, options, stopping, &y);
    EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient) << summary.BriefReport();
    EXPECT_LT((y - quadratic.minimiser()).norm(), 1e-4);
  }
}

TEST(RpropOptions, BadValuesNameTheField) {
  RpropOptions options;
  options.delta_increase = 0.9;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("rprop.delta_increase"), std::string::npos);
  options = RpropOptions::Proben1Mlp();
  options.delta_initial_random_low = 0.5;  // above high = 0.2
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("rprop.delta_initial_random_low"), std::string::npos);
}

}  // namespace
}  // namespace propsense::train
