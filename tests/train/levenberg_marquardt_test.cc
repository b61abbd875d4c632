// trainlm: the first steps by hand (mu sequence and the damped normal-equation solve), minima,
// regression recovery and the mu_max stop.
#include "propsense/train/levenberg_marquardt.h"

#include <gtest/gtest.h>

#include <cmath>

#include "propsense/train/network.h"
#include "propsense/train/network_objective.h"
#include "train/test_functions.h"

namespace propsense::train {
namespace {

using testing::ExponentialRegression;
using testing::RosenbrockResiduals;
using testing::WoodResiduals;

// Rosenbrock residuals and Jacobian written out again, independently of test_functions.h.
double HandCost(double x1, double x2) {
  const double r1 = 10.0 * (x2 - x1 * x1), r2 = 1.0 - x1;
  return (r1 * r1 + r2 * r2) / 2.0;
}

struct HandStep {
  double x1, x2, mu;
  int trials;
};

// One trainlm epoch by hand: (J^T J / m + mu I) dx = -J^T r / m (R2012b, m = 2 residuals)
// solved by Cramer's rule, mu *= 10 until the cost falls, then mu *= 0.1.
HandStep HandEpoch(double x1, double x2, double mu) {
  const double m = 2.0;
  const double r1 = 10.0 * (x2 - x1 * x1), r2 = 1.0 - x1;
  const double j11 = -20.0 * x1, j12 = 10.0, j21 = -1.0, j22 = 0.0;
  const double a11 = (j11 * j11 + j21 * j21) / m, a12 = (j11 * j12 + j21 * j22) / m,
               a22 = (j12 * j12 + j22 * j22) / m;
  const double b1 = -(j11 * r1 + j21 * r2) / m, b2 = -(j12 * r1 + j22 * r2) / m;
  for (int trial = 1;; ++trial) {
    const double m11 = a11 + mu, m22 = a22 + mu;
    const double det = m11 * m22 - a12 * a12;
    const double dx1 = (b1 * m22 - a12 * b2) / det;
    const double dx2 = (m11 * b2 - a12 * b1) / det;
    if (HandCost(x1 + dx1, x2 + dx2) < HandCost(x1, x2)) {
      return {x1 + dx1, x2 + dx2, mu * 0.1, trial};
    }
    mu *= 10.0;
  }
}

TEST(LevenbergMarquardt, FirstStepsMatchAHandComputation) {
  HandStep step{-1.2, 1.0, 1e-3, 0};
  std::vector<HandStep> expected;
  for (int k = 0; k < 3; ++k) {
    step = HandEpoch(step.x1, step.x2, step.mu);
    expected.push_back(step);
  }
  for (int epochs = 1; epochs <= 3; ++epochs) {
    RosenbrockResiduals f;
    Vector x = RosenbrockResiduals::Start();
    StoppingCriteria stopping;
    stopping.max_epochs = epochs;
    const TrainingSummary summary =
        MinimizeLevenbergMarquardt(f, LevenbergMarquardtOptions{}, stopping, &x);
    ASSERT_EQ(summary.epochs, epochs);
    const HandStep& e = expected[static_cast<size_t>(epochs - 1)];
    EXPECT_NEAR(x[0], e.x1, 1e-12);
    EXPECT_NEAR(x[1], e.x2, 1e-12);
    EXPECT_NEAR(summary.record.back().mu, e.mu, 1e-15 * e.mu);
    EXPECT_NEAR(summary.record.back().cost, HandCost(e.x1, e.x2), 1e-12);
  }
  EXPECT_DOUBLE_EQ(1e-3, LevenbergMarquardtOptions{}.mu);
  // The Gauss–Newton-like first trial from (-1.2, 1) overshoots, so mu had to grow: the hand
  // sequence covers the mu *= mu_inc branch as well as mu *= mu_dec.
  EXPECT_GT(expected[0].trials, 1);
  EXPECT_NEAR(expected[0].mu, 1e-3 * std::pow(10.0, expected[0].trials - 1) * 0.1,
              1e-15);
}

TEST(LevenbergMarquardt, ReachesTheRosenbrockAndWoodMinima) {
  {
    RosenbrockResiduals f;
    Vector x = RosenbrockResiduals::Start();
    const TrainingSummary summary =
        MinimizeLevenbergMarquardt(f, LevenbergMarquardtOptions{}, StoppingCriteria{}, &x);
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    EXPECT_LT((x - Vector::Ones(2)).norm(), 1e-6);
  }
  {
    WoodResiduals f;
    Vector x = WoodResiduals::Start();
    const TrainingSummary summary =
        MinimizeLevenbergMarquardt(f, LevenbergMarquardtOptions{}, StoppingCriteria{}, &x);
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    EXPECT_LT((x - Vector::Ones(4)).norm(), 1e-6);
  }
}

TEST(LevenbergMarquardt, RecoversTheExponentialModelFromNoisyData) {
  ExponentialRegression f;
  Vector x = ExponentialRegression::Start();
  const TrainingSummary summary =
      MinimizeLevenbergMarquardt(f, LevenbergMarquardtOptions{}, StoppingCriteria{}, &x);
  EXPECT_TRUE(summary.usable()) << summary.BriefReport();
  // Noise sigma = 0.01 on 50 points: the fitted a, b, c lie within a few standard errors
  // (~0.01) of the truth; the residual mean square is close to sigma^2.
  EXPECT_NEAR(x[0], ExponentialRegression::kA, 0.05);
  EXPECT_NEAR(x[1], ExponentialRegression::kB, 0.05);
  EXPECT_NEAR(x[2], ExponentialRegression::kC, 0.05);
  EXPECT_NEAR(summary.final_cost, 1e-4, 0.5e-4);
}

// Normal equations that point the wrong way: no LM step can lower the cost.
class Misleading : public RosenbrockResiduals {
 public:
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    *cost = 1.0 + (x - Start()).squaredNorm();
    if (gradient) *gradient = 2.0 * (x - Start());
    return true;
  }
};

TEST(LevenbergMarquardt, StopsWhenMuExceedsMuMax) {
  Misleading f;
  Vector x = RosenbrockResiduals::Start();
  const TrainingSummary summary =
      MinimizeLevenbergMarquardt(f, LevenbergMarquardtOptions{}, StoppingCriteria{}, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kMuMax) << summary.BriefReport();
  // MATLAB R2012b counts the epoch in which mu passed mu_max (weights unchanged).
  EXPECT_EQ(summary.epochs, 1);
  EXPECT_EQ(x, RosenbrockResiduals::Start());
  // mu = 1e-3, 1e-2, ..., 1e10: 14 trials, plus the initial cost.
  EXPECT_EQ(summary.num_cost_evaluations, 15);
}

// A 3-15-1 network (76 weights, above kLapackMinUnknowns = 64): trainlm with the LAPACK solve
// (where built with it) and with Eigen's LLT follow the same path: the same epochs and mu
// sequence (hence cost evaluations), weights within rounding of each other.
TEST(LevenbergMarquardt, LapackAndEigenSolvesFollowTheSameTrajectory) {
  NetworkSpec spec;
  spec.num_inputs = 3;
  spec.hidden_sizes = {15};
  spec.num_outputs = 1;
  const Eigen::Index rows = 300;
  Matrix inputs(3, rows), targets(1, rows);
  for (Eigen::Index s = 0; s < rows; ++s) {
    const double t = static_cast<double>(s) / static_cast<double>(rows);
    inputs.col(s) << std::sin(7.0 * t), std::cos(3.0 * t), 2.0 * t - 1.0;
    // A smooth map plus a deterministic rough part the net cannot fit (the cost stays away
    // from zero, where its relative rounding would grow).
    targets(0, s) = std::sin(inputs(0, s) + 0.5 * inputs(1, s)) * inputs(2, s) +
                    0.05 * std::sin(1000.0 * t * t);
  }
  Vector x0;
  InitializeParameters(spec, InitializationOptions{}, &x0);
  ASSERT_EQ(x0.size(), 76);
  StoppingCriteria stopping;
  stopping.max_epochs = 8;
  stopping.max_fail = 0;
  stopping.min_gradient = 0.0;
  Vector x[2] = {x0, x0};
  TrainingSummary summary[2];
  for (int k = 0; k < 2; ++k) {
    NetworkObjective f(spec, inputs, targets);
    LevenbergMarquardtOptions options;
    options.use_lapack = k == 1;
    summary[k] = MinimizeLevenbergMarquardt(f, options, stopping, &x[k]);
    ASSERT_TRUE(summary[k].usable()) << summary[k].BriefReport();
  }
  EXPECT_EQ(summary[1].epochs, 8);
  EXPECT_EQ(summary[1].epochs, summary[0].epochs);
  EXPECT_EQ(summary[1].num_cost_evaluations, summary[0].num_cost_evaluations);
  EXPECT_LT(summary[1].final_cost, summary[1].initial_cost);
  // Eight steps, each solved to about 1e-15 relative (damped_solve_test), the rounding
  // differences carried through the net's nonlinearity: 3e-13 (weights) and 5e-15 (cost)
  // measured; a wrong solve on either path would differ at O(1).
  EXPECT_LE((x[1] - x[0]).norm() / x[0].norm(), 1e-11);
  EXPECT_NEAR(summary[1].final_cost, summary[0].final_cost, 1e-13 * summary[0].final_cost);
}

TEST(LevenbergMarquardtOptions, BadValuesNameTheField) {
  LevenbergMarquardtOptions options;
  options.mu_max = 1e-4;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("levenberg_marquardt.mu_max"), std::string::npos);
}

}  // namespace
}  // namespace propsense::train
