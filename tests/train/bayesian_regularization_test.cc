// trainbr against an independent closed-form MacKay fixed point on a linear model, and on the
// exponential regression.
#include "propsense/train/bayesian_regularization.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "train/test_functions.h"

namespace propsense::train {
namespace {

// y = A x + noise with a cubic-polynomial design on 40 points (the x^3 column is nearly
// redundant, so the evidence shrinks it).
class LinearModel : public testing::ResidualFunction {
 public:
  LinearModel() : ResidualFunction(4, 40), a_(40, 4), y_(40) {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> noise(0.0, 0.1);
    for (int i = 0; i < 40; ++i) {
      const double t = -1.0 + 2.0 * i / 39.0;
      a_(i, 0) = 1.0, a_(i, 1) = t, a_(i, 2) = t * t, a_(i, 3) = t * t * t;
      y_[i] = 0.5 + 1.0 * t - 0.8 * t * t + noise(rng);
    }
  }
  void Residuals(const Eigen::Ref<const Vector>& x, Vector* r, Matrix* j) const override {
    *r = a_ * x - y_;
    if (j) *j = a_;
  }
  const Matrix& a() const { return a_; }
  const Vector& y() const { return y_; }

 private:
  Matrix a_;
  Vector y_;
};

TEST(BayesianRegularization, ConvergesToTheMacKayFixedPointOfALinearModel) {
  LinearModel f;
  // Independent fixed-point iteration (MacKay 1992 eqs. 4.9-4.10; Foresee & Hagan 1997):
  // x = (beta A^T A + alpha I)^{-1} beta A^T y, gamma = n - alpha tr((beta A^T A + alpha I)^-1),
  // alpha = gamma / (2 |x|^2), beta = (m - gamma) / (2 |A x - y|^2).
  const Matrix ata = f.a().transpose() * f.a();
  const Vector aty = f.a().transpose() * f.y();
  double alpha = 0.01, beta = 1.0, gamma = 0.0;
  Vector x_mp(4);
  for (int k = 0; k < 2000; ++k) {
    const Matrix h = beta * ata + alpha * Matrix::Identity(4, 4);
    const Matrix h_inverse = h.inverse();
    x_mp = h_inverse * (beta * aty);
    gamma = 4.0 - alpha * h_inverse.trace();
    alpha = gamma / (2.0 * x_mp.squaredNorm());
    beta = (40.0 - gamma) / (2.0 * (f.a() * x_mp - f.y()).squaredNorm());
  }
  Vector x = Vector::Zero(4);
  x[0] = 0.1;  // E_W > 0 at the start
  StoppingCriteria stopping;
  stopping.max_epochs = 500;
  const TrainingSummary summary =
      MinimizeBayesianRegularization(f, BayesianRegularizationOptions{}, stopping, &x);
  EXPECT_TRUE(summary.usable()) << summary.BriefReport();
  EXPECT_NEAR(summary.effective_parameters, gamma, 1e-3);
  EXPECT_LT((x - x_mp).norm(), 1e-4);
  EXPECT_GT(gamma, 2.0);
  EXPECT_LT(gamma, 4.0);
  EXPECT_NEAR(summary.sum_squared_weights, x.squaredNorm(), 1e-12);
  EXPECT_EQ(summary.record.front().effective_parameters, 4.0);  // starts from gamma = N
}

// y = A x + noise with 80 Gaussian columns on 100 rows, half of the true coefficients zero, noisy
// enough that the evidence shrinks many directions (gamma well inside (0, 80)): 80
// unknowns, so trainbr's damped solve and trace go through LAPACK where it is built in
// (internal/damped_solve.h: from 64) and through Eigen's LLT with use_lapack = false.
class WideLinearModel : public testing::ResidualFunction {
 public:
  static constexpr int kColumns = 80, kRows = 100;
  WideLinearModel() : ResidualFunction(kColumns, kRows), a_(kRows, kColumns), y_(kRows) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    for (int c = 0; c < kColumns; ++c) {
      for (int r = 0; r < kRows; ++r) a_(r, c) = normal(rng);
    }
    Vector truth = Vector::Zero(kColumns);
    for (int c = 0; c < kColumns; c += 2) truth[c] = 0.3 * normal(rng);
    for (int r = 0; r < kRows; ++r) y_[r] = a_.row(r).dot(truth) + 2.0 * normal(rng);
  }
  void Residuals(const Eigen::Ref<const Vector>& x, Vector* r, Matrix* j) const override {
    *r = a_ * x - y_;
    if (j) *j = a_;
  }
  const Matrix& a() const { return a_; }
  const Vector& y() const { return y_; }

 private:
  Matrix a_;
  Vector y_;
};

TEST(BayesianRegularization, ReachesTheMacKayFixedPointOfAWideLinearModelByEitherSolver) {
  WideLinearModel f;
  const int n = WideLinearModel::kColumns;
  const double m = WideLinearModel::kRows;
  // The independent fixed point as above (explicit inverse by Eigen's LU).
  const Matrix ata = f.a().transpose() * f.a();
  const Vector aty = f.a().transpose() * f.y();
  double alpha = 0.01, beta = 1.0, gamma = 0.0;
  Vector x_mp(n);
  for (int k = 0; k < 500; ++k) {
    const Matrix h = beta * ata + alpha * Matrix::Identity(n, n);
    const Matrix h_inverse = h.inverse();
    x_mp = h_inverse * (beta * aty);
    gamma = n - alpha * h_inverse.trace();
    alpha = gamma / (2.0 * x_mp.squaredNorm());
    beta = (m - gamma) / (2.0 * (f.a() * x_mp - f.y()).squaredNorm());
  }
  ASSERT_GT(gamma, 30.0);  // the zero coefficients are shrunk: gamma well inside (0, n)
  ASSERT_LT(gamma, 75.0);
  for (const bool use_lapack : {false, true}) {
    SCOPED_TRACE(use_lapack);
    Vector x = Vector::Zero(n);
    x[0] = 0.1;
    StoppingCriteria stopping;
    stopping.max_epochs = 500;
    BayesianRegularizationOptions options;
    options.use_lapack = use_lapack;
    const TrainingSummary summary = MinimizeBayesianRegularization(f, options, stopping, &x);
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    EXPECT_NEAR(summary.effective_parameters, gamma, 1e-3);
    EXPECT_LT((x - x_mp).norm(), 1e-4);
  }
}

TEST(BayesianRegularization, FitsTheExponentialRegressionWithNearlyAllParametersEffective) {
  testing::ExponentialRegression f;
  Vector x = testing::ExponentialRegression::Start();
  StoppingCriteria stopping;
  stopping.max_epochs = 500;
  const TrainingSummary summary =
      MinimizeBayesianRegularization(f, BayesianRegularizationOptions{}, stopping, &x);
  EXPECT_TRUE(summary.usable()) << summary.BriefReport();
  EXPECT_NEAR(x[0], testing::ExponentialRegression::kA, 0.05);
  EXPECT_NEAR(x[1], testing::ExponentialRegression::kB, 0.05);
  EXPECT_NEAR(x[2], testing::ExponentialRegression::kC, 0.05);
  // Three well-determined parameters against 50 points: gamma close to 3.
  EXPECT_GT(summary.effective_parameters, 2.9);
  EXPECT_LE(summary.effective_parameters, 3.0);
}

TEST(BayesianRegularization, DoesNotStopOnValidationByDefault) {
  testing::ExponentialRegression f;
  Vector x = testing::ExponentialRegression::Start();
  TrainingHooks hooks;
  int call = 0;
  hooks.validation_cost = [&](const Eigen::Ref<const Vector>&) { return 1.0 + call++; };
  StoppingCriteria stopping;
  stopping.max_epochs = 20;
  stopping.min_gradient = 0.0;  // keep going past convergence
  const TrainingSummary summary =
      MinimizeBayesianRegularization(f, BayesianRegularizationOptions{}, stopping, &x, hooks);
  EXPECT_NE(summary.stop_reason, StopReason::kMaxFail);
  EXPECT_EQ(summary.best_epoch, summary.epochs);  // the last iterate, not the best validation
  EXPECT_GT(summary.record.back().validation_failures, 6) << summary.BriefReport();
}

TEST(BayesianRegularizationOptions, DefaultsAreTrainbrsAndBadValuesNameTheField) {
  BayesianRegularizationOptions options;
  EXPECT_EQ(options.mu, 0.005);
  EXPECT_EQ(options.mu_max, 1e10);
  options.mu_decrease = 2.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("bayesian_regularization.mu_decrease"), std::string::npos);
}

}  // namespace
}  // namespace propsense::train
