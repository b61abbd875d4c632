#include "propsense/train/scaler.h"

#include <gtest/gtest.h>

#include "propsense/train/error.h"

namespace propsense::train {
namespace {

TEST(Scaler, MapMinMaxMatchesMatlabNumbersWorkedByHand) {
  // Row 0: min 2, max 6 -> y = 2 (x - 2) / 4 - 1; row 1: min -10, max 30 -> y = (x + 10) / 20 - 1.
  Matrix raw(2, 3);
  raw << 2, 4, 6,
         -10, 30, 10;
  const Scaler scaler = Scaler::Fit(raw, {});
  Matrix scaled;
  scaler.Apply(raw, &scaled);
  EXPECT_DOUBLE_EQ(scaled(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(scaled(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(scaled(0, 2), 1.0);
  EXPECT_DOUBLE_EQ(scaled(1, 0), -1.0);
  EXPECT_DOUBLE_EQ(scaled(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(scaled(1, 2), 0.0);
  // New data is mapped with the training settings, so it may leave [-1, 1].
  Matrix fresh(2, 1);
  fresh << 8, -20;
  scaler.Apply(fresh, &scaled);
  EXPECT_DOUBLE_EQ(scaled(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(scaled(1, 0), -1.5);
}

TEST(Scaler, MapMinMaxHonoursACustomRange) {
  Matrix raw(1, 2);
  raw << 0, 10;
  ScalerOptions options;
  options.y_min = 0.0;
  options.y_max = 1.0;
  const Scaler scaler = Scaler::Fit(raw, options);
  Matrix x(1, 1), y;
  x << 2.5;
  scaler.Apply(x, &y);
  EXPECT_DOUBLE_EQ(y(0, 0), 0.25);
}

TEST(Scaler, MapStdUsesSampleStandardDeviation) {
  // mean 4, sample std sqrt(((2)^2 + 0 + 2^2) / 2) = 2 -> y = (x - 4) / 2.
  Matrix raw(1, 3);
  raw << 2, 4, 6;
  ScalerOptions options;
  options.method = ScalingMethod::kMapStd;
  const Scaler scaler = Scaler::Fit(raw, options);
  Matrix y;
  scaler.Apply(raw, &y);
  EXPECT_DOUBLE_EQ(y(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(y(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(y(0, 2), 1.0);
  EXPECT_DOUBLE_EQ(scaler.parameters().x_std(0), 2.0);
}

TEST(Scaler, ConstantRowsAreRemovedAndRestoredOnReverse) {
  Matrix raw(3, 4);
  raw << 1, 2, 3, 4,
         7, 7, 7, 7,
         0, 5, 10, 5;
  const Scaler scaler = Scaler::Fit(raw, {});
  ASSERT_EQ(scaler.num_kept(), 2);
  ASSERT_EQ(scaler.removed_rows().size(), 1u);
  EXPECT_EQ(scaler.removed_rows()[0], 1);
  Matrix scaled, back;
  scaler.Apply(raw, &scaled);
  EXPECT_EQ(scaled.rows(), 2);
  scaler.Reverse(scaled, &back);
  ASSERT_EQ(back.rows(), 3);
  EXPECT_TRUE(back.isApprox(raw, 1e-14));
  EXPECT_DOUBLE_EQ(back(1, 2), 7.0);
}

TEST(Scaler, ConstantRowKeptIsPassedThroughUnchangedLikeMatlab) {
  // mapminmax with xmax == xmin sets gain 1 and xoffset ymin, so y = x.
  Matrix raw(1, 3);
  raw << 3, 3, 3;
  ScalerOptions options;
  options.remove_constant_rows = false;
  for (ScalingMethod method : {ScalingMethod::kMapMinMax, ScalingMethod::kMapStd}) {
    options.method = method;
    const Scaler scaler = Scaler::Fit(raw, options);
    Matrix y;
    Matrix x(1, 2);
    x << 3, 5;
    scaler.Apply(x, &y);
    EXPECT_DOUBLE_EQ(y(0, 0), 3.0) << ToString(method);
    EXPECT_DOUBLE_EQ(y(0, 1), 5.0) << ToString(method);
  }
}

TEST(Scaler, RoundTripIsExactToRoundingForEveryMethod) {
  Matrix raw = Matrix::Random(4, 50) * 1000.0;
  raw.row(2).array() += 1e5;
  for (ScalingMethod method :
       {ScalingMethod::kMapMinMax, ScalingMethod::kMapStd, ScalingMethod::kNone}) {
    ScalerOptions options;
    options.method = method;
    const Scaler scaler = Scaler::Fit(raw, options);
    Matrix scaled, back;
    scaler.Apply(raw, &scaled);
    scaler.Reverse(scaled, &back);
    EXPECT_LT((back - raw).cwiseAbs().maxCoeff(), 1e-9) << ToString(method);
  }
}

TEST(Scaler, RestoredFromParametersBehavesTheSame) {
  Matrix raw = Matrix::Random(3, 20);
  const Scaler a = Scaler::Fit(raw, {});
  const Scaler b = Scaler::FromParameters(a.parameters());
  Matrix ya, yb;
  a.Apply(raw, &ya);
  b.Apply(raw, &yb);
  EXPECT_EQ(ya, yb);
}

TEST(Scaler, RejectsNonFiniteValuesNamingTheFeature) {
  Matrix raw(2, 2);
  raw << 1, 2, 3, std::numeric_limits<double>::quiet_NaN();
  try {
    Scaler::Fit(raw, {}, {"shaft_speed_rps", "torque_nm"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("torque_nm"), std::string::npos) << e.what();
  }
}

TEST(Scaler, OptionsValidationNamesTheField) {
  ScalerOptions options;
  options.y_min = 1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("y_max"), std::string::npos);
  EXPECT_EQ(ScalingMethodFromString("zscore"), ScalingMethod::kMapStd);
  EXPECT_FALSE(ScalingMethodFromString("log").has_value());
}

}  // namespace
}  // namespace propsense::train
