#include "propsense/train/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "propsense/train/error.h"

namespace propsense::train {
namespace {

TEST(RegressionMetrics, MatchHandComputedValues) {
  // t = 1 2 3 4, y = 1.5 2 2.5 5: errors 0.5 0 -0.5 1.
  Eigen::RowVectorXd t(4), y(4);
  t << 1, 2, 3, 4;
  y << 1.5, 2, 2.5, 5;
  const RegressionMetrics m = ComputeRegressionMetrics(y, t);
  EXPECT_EQ(m.count, 4);
  EXPECT_DOUBLE_EQ(m.mse, (0.25 + 0 + 0.25 + 1) / 4);  // 0.375
  EXPECT_DOUBLE_EQ(m.rmse, std::sqrt(0.375));
  EXPECT_DOUBLE_EQ(m.mae, 2.0 / 4);
  EXPECT_DOUBLE_EQ(m.max_error, 1.0);
  // Sum (t - 2.5)^2 = 5, so R^2 = 1 - 1.5 / 5.
  EXPECT_DOUBLE_EQ(m.r_squared, 0.7);
  // Line y = m t + b: mean y = 2.75; S_ty = (-1.5)(-1.25) + (-0.5)(-0.75) + (0.5)(-0.25) +
  // (1.5)(2.25) = 1.875 + 0.375 - 0.125 + 3.375 = 5.5 -> slope 1.1, intercept 2.75 - 2.75 = 0.
  EXPECT_NEAR(m.slope, 1.1, 1e-15);
  EXPECT_NEAR(m.intercept, 0.0, 1e-15);
  // S_yy = 1.5625 + 0.5625 + 0.0625 + 5.0625 = 7.25 -> R = 5.5 / sqrt(5 * 7.25).
  EXPECT_NEAR(m.r, 5.5 / std::sqrt(36.25), 1e-15);
}

TEST(RegressionMetrics, PerfectFitHasUnitSlopeAndR) {
  Eigen::RowVectorXd t = Eigen::RowVectorXd::LinSpaced(10, -3, 7);
  const RegressionMetrics m = ComputeRegressionMetrics(t, t);
  EXPECT_DOUBLE_EQ(m.mse, 0.0);
  EXPECT_DOUBLE_EQ(m.r_squared, 1.0);
  EXPECT_NEAR(m.slope, 1.0, 1e-15);
  EXPECT_NEAR(m.r, 1.0, 1e-15);
}

TEST(RegressionMetrics, ConstantTargetsGiveNanForRelativeMeasures) {
  Eigen::RowVectorXd t = Eigen::RowVectorXd::Constant(3, 2.0), y(3);
  y << 1, 2, 3;
  const RegressionMetrics m = ComputeRegressionMetrics(y, t);
  EXPECT_TRUE(std::isnan(m.r_squared));
  EXPECT_TRUE(std::isnan(m.r));
  EXPECT_DOUBLE_EQ(m.mse, 2.0 / 3);
}

TEST(RegressionMetrics, PerOutputUsesEachRow) {
  Matrix t(2, 2), y(2, 2);
  t << 0, 1, 10, 20;
  y << 0, 2, 10, 20;
  const auto m = PerOutputMetrics(y, t);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0].mse, 0.5);
  EXPECT_DOUBLE_EQ(m[1].mse, 0.0);
  EXPECT_THROW(PerOutputMetrics(y, Matrix::Zero(3, 2)), InputError);
}

TEST(SquaredErrorPercentage, FollowsPrecheltsDefinition) {
  // N = 2 outputs, P = 2 patterns, SSE = 0.01 + 0.04 + 0 + 0.09 = 0.14 -> 100 * 0.14 / 4 = 3.5.
  Matrix t(2, 2), y(2, 2);
  t << 0.5, 0.2, 1.0, 0.0;
  y << 0.6, 0.4, 1.0, 0.3;
  EXPECT_NEAR(SquaredErrorPercentage(y, t), 3.5, 1e-12);
  // Output range [-1, 1] doubles it.
  EXPECT_NEAR(SquaredErrorPercentage(y, t, -1.0, 1.0), 7.0, 1e-12);
}

}  // namespace
}  // namespace propsense::train
