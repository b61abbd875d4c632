// trainscg against a hand computation of Moller's (1993) steps, and on the test functions.
#include "propsense/train/scaled_conjugate_gradient.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>

#include "train/test_functions.h"

namespace propsense::train {
namespace {

// E(w) = 1/2 w^T A w - b^T w + 10 with A = [[3, 1], [1, 2]], b = (1, 1) (the constant keeps
// the cost above the default goal 0).
class SmallQuadratic : public DifferentiableFunction {
 public:
  Eigen::Index num_parameters() const override { return 2; }
  bool Evaluate(const Eigen::Ref<const Vector>& w, double* cost, Vector* gradient) override {
    *cost = 0.5 * w.dot(a * w) - b.dot(w) + 10.0;
    if (gradient) *gradient = a * w - b;
    return true;
  }
  Matrix a{{3.0, 1.0}, {1.0, 2.0}};
  Vector b{{1.0, 1.0}};
};

// E(w) = 1/2 (w1^2 - w2^2) + 1/4 w2^4 + 10: negative curvature along w2 near w2 = 0.
class SaddleQuartic : public DifferentiableFunction {
 public:
  Eigen::Index num_parameters() const override { return 2; }
  bool Evaluate(const Eigen::Ref<const Vector>& w, double* cost, Vector* gradient) override {
    *cost = 0.5 * (w[0] * w[0] - w[1] * w[1]) + 0.25 * std::pow(w[1], 4) + 10.0;
    if (gradient) *gradient = Vector{{w[0], -w[1] + std::pow(w[1], 3)}};
    return true;
  }
};

TrainingSummary RunEpochs(DifferentiableFunction& f, Vector* w, int epochs) {
  StoppingCriteria stopping;
  stopping.max_epochs = epochs;
  stopping.min_gradient = 0.0;
  return MinimizeScaledConjugateGradient(f, ScaledConjugateGradientOptions{}, stopping, w);
}

TEST(ScaledConjugateGradient, FirstTwoStepsMatchAHandComputationOnAQuadratic) {
  SmallQuadratic f;
  const Matrix& a = f.a;
  const Vector& b = f.b;
  double lambda = 5e-7;
  const auto cost = [&](const Vector& w) { return 0.5 * w.dot(a * w) - b.dot(w); };
  // Hand computation of steps 1-8 (training-reference §2d). For a quadratic the finite
  // difference s = (E'(w + sigma_k p) - E'(w)) / sigma_k equals A p.
  Vector w{{1.0, -1.0}};
  Vector r = b - a * w;  // (-1, 2)
  Vector p = r;
  // Epoch 1.
  double delta = p.dot(a * p) + lambda * p.squaredNorm();  // 7 + 5 lambda
  double mu = p.dot(r);                                      // 5
  double alpha1 = mu / delta;
  Vector w1 = w + alpha1 * p;
  double comparison = 2.0 * delta * (cost(w) - cost(w1)) / (mu * mu);
  ASSERT_GE(comparison, 0.75);  // success, lambda / 4
  Vector r1 = b - a * w1;
  // MATLAB R2012b restarts after the successful step of epoch 0 (rem(0, N) == 0): p = r.
  p = r1;
  lambda *= 0.25;
  const double lambda1 = lambda;
  // Epoch 2 (success, lambda_bar = 0).
  delta = p.dot(a * p) + lambda * p.squaredNorm();
  mu = p.dot(r1);
  const double alpha2 = mu / delta;
  const Vector w2 = w1 + alpha2 * p;
  comparison = 2.0 * delta * (cost(w1) - cost(w2)) / (mu * mu);
  ASSERT_GE(comparison, 0.75);
  const double lambda2 = 0.25 * lambda;

  Vector x{{1.0, -1.0}};
  TrainingSummary one = RunEpochs(f, &x, 1);
  ASSERT_EQ(one.epochs, 1) << one.BriefReport();
  EXPECT_NEAR(one.record[1].step, alpha1, 1e-9 * alpha1);
  EXPECT_NEAR(one.record[1].lambda, lambda1, 1e-12 * lambda1);
  EXPECT_NEAR((x - w1).norm(), 0.0, 1e-9);
  // Two gradients (at w and w + sigma_k p) and the gradient at w1; one cost-only trial.
  EXPECT_EQ(one.num_gradient_evaluations, 3);
  EXPECT_EQ(one.num_cost_evaluations, 4);

  x = Vector{{1.0, -1.0}};
  TrainingSummary two = RunEpochs(f, &x, 2);
  ASSERT_EQ(two.epochs, 2);
  EXPECT_NEAR(two.record[2].step, alpha2, 1e-7 * std::abs(alpha2));
  EXPECT_NEAR(two.record[2].lambda, lambda2, 1e-12 * lambda2);
  EXPECT_NEAR((x - w2).norm(), 0.0, 1e-8);
  // The restart makes the second step steepest descent, which still lowers the cost.
  EXPECT_LT(cost(w2), cost(w1));
}

TEST(ScaledConjugateGradient, MakesTheCurvatureEstimatePositiveOnNegativeCurvature) {
  SaddleQuartic f;
  const auto cost = [](const Vector& w) {
    return 0.5 * (w[0] * w[0] - w[1] * w[1]) + 0.25 * std::pow(w[1], 4);
  };
  const auto gradient = [](const Vector& w) {
    return Vector{{w[0], -w[1] + std::pow(w[1], 3)}};
  };
  const double sigma = 5e-5;
  double lambda = 5e-7, lambda_bar = 0.0;
  const Vector w{{0.1, 0.2}};
  const Vector r = -gradient(w);
  const Vector p = r;
  const double p2 = p.squaredNorm();
  const double sigma_k = sigma / std::sqrt(p2);
  const Vector s = (gradient(w + sigma_k * p) - gradient(w)) / sigma_k;
  double delta = p.dot(s);
  delta += (lambda - lambda_bar) * p2;
  ASSERT_LE(delta, 0.0);  // step 4 applies
  lambda_bar = 2.0 * (lambda - delta / p2);
  delta = -delta + lambda * p2;
  lambda = lambda_bar;
  const double mu = p.dot(r);
  const double alpha = mu / delta;
  const Vector w1 = w + alpha * p;
  const double comparison = 2.0 * delta * (cost(w) - cost(w1)) / (mu * mu);
  ASSERT_GE(comparison, 0.0);
  if (comparison >= 0.75) lambda *= 0.25;
  // p is updated before step 8 (as MATLAB's trainscg); step 8 only if comparison < 0.25.
  const Vector r1 = -gradient(w1);
  const Vector p1 = r1 + ((r1.squaredNorm() - r1.dot(r)) / mu) * p;
  if (comparison < 0.25) lambda += delta * (1.0 - comparison) / p1.squaredNorm();

  Vector x = w;
  const TrainingSummary summary = RunEpochs(f, &x, 1);
  ASSERT_EQ(summary.epochs, 1) << summary.BriefReport();
  EXPECT_NEAR(summary.record[1].step, alpha, 1e-6 * alpha);
  EXPECT_NEAR(summary.record[1].lambda, lambda, 1e-6 * lambda);
  EXPECT_NEAR((x - w1).norm(), 0.0, 1e-6);
}

TEST(ScaledConjugateGradient, MinimisesRosenbrockFromTheStandardStart) {
  testing::Rosenbrock f;
  Vector x{{-1.2, 1.0}};
  StoppingCriteria stopping;
  stopping.max_epochs = 2000;
  const TrainingSummary summary =
      MinimizeScaledConjugateGradient(f, ScaledConjugateGradientOptions{}, stopping, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient) << summary.BriefReport();
  EXPECT_NEAR((x - Vector{{1.0, 1.0}}).norm(), 0.0, 1e-4);
}

TEST(ScaledConjugateGradient, MinimisesWoodFromTheStandardStart) {
  testing::Wood f;
  Vector x{{-3.0, -1.0, -3.0, -1.0}};
  StoppingCriteria stopping;
  stopping.max_epochs = 5000;
  const TrainingSummary summary =
      MinimizeScaledConjugateGradient(f, ScaledConjugateGradientOptions{}, stopping, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient) << summary.BriefReport();
  EXPECT_NEAR((x - Vector::Ones(4)).norm(), 0.0, 1e-4);
}

TEST(ScaledConjugateGradient, InvalidSigmaIsNamed) {
  for (const double sigma : {0.0, -1e-5, std::numeric_limits<double>::infinity()}) {
    ScaledConjugateGradientOptions options;
    options.sigma = sigma;
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << sigma;
    EXPECT_NE(error.find("scg.sigma"), std::string::npos) << error;
  }
}

TEST(ScaledConjugateGradient, InvalidLambdaIsNamed) {
  for (const double lambda : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    ScaledConjugateGradientOptions options;
    options.lambda = lambda;
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << lambda;
    EXPECT_NE(error.find("scg.lambda"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace propsense::train
