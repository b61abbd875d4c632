#include "propsense/train/gradient_check.h"

#include <cmath>

#include <gtest/gtest.h>

#include "propsense/train/error.h"

namespace propsense::train {
namespace {

// f(x) = sum_i exp(x_i) + x_0 x_1 with analytic gradient; `wrong` perturbs gradient entry 1.
class Smooth final : public DifferentiableFunction {
 public:
  explicit Smooth(double wrong = 0.0) : wrong_(wrong) {}
  Eigen::Index num_parameters() const override { return 3; }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    *cost = x.array().exp().sum() + x(0) * x(1);
    if (gradient != nullptr) {
      *gradient = x.array().exp().matrix();
      (*gradient)(0) += x(1);
      (*gradient)(1) += x(0) + wrong_;
    }
    return true;
  }

 private:
  double wrong_;
};

// Residuals r(x) = (x_0^2 - 1, x_0 x_1, sin x_1) with cost r^T r / 3.
void Residuals(const Eigen::Ref<const Vector>& x, Vector* r) {
  r->resize(3);
  *r << x(0) * x(0) - 1.0, x(0) * x(1), std::sin(x(1));
}
Matrix AnalyticJacobian(const Eigen::Ref<const Vector>& x) {
  Matrix j(3, 2);
  j << 2 * x(0), 0.0, x(1), x(0), 0.0, std::cos(x(1));
  return j;
}

class SmallLeastSquares final : public LeastSquaresFunction {
 public:
  explicit SmallLeastSquares(double wrong = 0.0) : wrong_(wrong) {}
  Eigen::Index num_parameters() const override { return 2; }
  Eigen::Index num_residuals() const override { return 3; }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    Vector r;
    Residuals(x, &r);
    *cost = r.squaredNorm() / 3.0;
    if (gradient != nullptr) *gradient = 2.0 / 3.0 * AnalyticJacobian(x).transpose() * r;
    return true;
  }
  bool EvaluateNormalEquations(const Eigen::Ref<const Vector>& x, double* sum_squares,
                               Vector* jt_r, Matrix* jt_j) override {
    Vector r;
    Residuals(x, &r);
    Matrix j = AnalyticJacobian(x);
    j(2, 1) += wrong_;
    *sum_squares = r.squaredNorm();
    *jt_r = j.transpose() * r;
    *jt_j = j.transpose() * j;
    return true;
  }

 private:
  double wrong_;
};

TEST(GradientCheck, NumericGradientOfASmoothFunctionIsSecondOrderAccurate) {
  Smooth f;
  Vector x(3);
  x << 0.3, -1.2, 2.0;
  Vector exact;
  double cost = 0.0;
  f.Evaluate(x, &cost, &exact);
  Vector coarse;
  Vector fine;
  ASSERT_TRUE(NumericGradient(f, x, 1e-2, &coarse));
  ASSERT_TRUE(NumericGradient(f, x, 5e-3, &fine));
  const double coarse_error = (coarse - exact).norm();
  const double fine_error = (fine - exact).norm();
  EXPECT_NEAR(coarse_error / fine_error, 4.0, 0.2);  // halving h quarters the error: O(h^2)
}

TEST(GradientCheck, AcceptsACorrectGradientAndRejectsAWrongOne) {
  Vector x(3);
  x << 0.3, -1.2, 2.0;
  Smooth right;
  const GradientCheckResult ok = CheckGradient(right, x);
  EXPECT_TRUE(ok.passed) << ok.ToString();
  EXPECT_LT(ok.max_error, 1e-8);
  Smooth wrong(1e-4);
  const GradientCheckResult bad = CheckGradient(wrong, x);
  EXPECT_FALSE(bad.passed);
  EXPECT_EQ(bad.worst_index, 1);
  EXPECT_NE(bad.ToString().find("FAILED"), std::string::npos);
}

TEST(GradientCheck, NumericJacobianMatchesTheAnalyticJacobian) {
  Vector x(2);
  x << 0.7, -0.4;
  const Matrix numeric = NumericJacobian(Residuals, x, 1e-6);
  EXPECT_LT((numeric - AnalyticJacobian(x)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(GradientCheck, NormalEquationsCheckCatchesAWrongJacobianEntry) {
  Vector x(2);
  x << 0.7, -0.4;
  SmallLeastSquares right;
  const NormalEquationsCheckResult ok = CheckNormalEquations(right, Residuals, x);
  EXPECT_TRUE(ok.passed) << ok.ToString();
  SmallLeastSquares wrong(1e-3);
  const NormalEquationsCheckResult bad = CheckNormalEquations(wrong, Residuals, x);
  EXPECT_FALSE(bad.passed) << bad.ToString();
  EXPECT_GT(bad.jt_j_error, 1e-4);
}

TEST(GradientCheck, OptionsValidationNamesTheBadField) {
  std::string error;
  EXPECT_FALSE((GradientCheckOptions{0.0, 1e-6}).IsValid(&error));
  EXPECT_NE(error.find("relative_step"), std::string::npos);
  EXPECT_FALSE((GradientCheckOptions{1e-6, -1.0}).IsValid(&error));
  EXPECT_NE(error.find("tolerance"), std::string::npos);
  Smooth f;
  EXPECT_THROW(CheckGradient(f, Vector::Zero(3), {2.0, 1e-6}), InputError);
}

}  // namespace
}  // namespace propsense::train
