#include "propsense/train/activation.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace propsense::train {
namespace {

const std::vector<Activation> kAll = {Activation::kTanh, Activation::kLogistic,
                                      Activation::kLinear, Activation::kRelu,
                                      Activation::kElliott};

// Distance in units of the last place of `truth`.
double UlpError(double value, double truth) {
  if (value == truth) return 0.0;
  const double ulp = std::nextafter(std::abs(truth), std::numeric_limits<double>::infinity()) -
                     std::abs(truth);
  return std::abs(value - truth) / ulp;
}

TEST(Activation, NamesRoundTripAndAliasesAreAccepted) {
  for (Activation a : kAll) EXPECT_EQ(ActivationFromString(ToString(a)), a);
  EXPECT_EQ(ToString(Activation::kTanh), "tansig");
  EXPECT_EQ(ToString(Activation::kLogistic), "logsig");
  EXPECT_EQ(ToString(Activation::kLinear), "purelin");
  EXPECT_EQ(ActivationFromString("tanh"), Activation::kTanh);
  EXPECT_EQ(ActivationFromString("sigmoid"), Activation::kLogistic);
  EXPECT_EQ(ActivationFromString("logistic"), Activation::kLogistic);
  EXPECT_EQ(ActivationFromString("identity"), Activation::kLinear);
  EXPECT_EQ(ActivationFromString("linear"), Activation::kLinear);
  EXPECT_EQ(ActivationFromString("poslin"), Activation::kRelu);
  EXPECT_EQ(ActivationFromString("elliot"), Activation::kElliott);
  EXPECT_FALSE(ActivationFromString("softmax").has_value());
  EXPECT_FALSE(ActivationFromString("").has_value());
}

TEST(Activation, ScalarDerivativesMatchCentralDifferences) {
  const double h = 1e-6;
  for (Activation a : kAll) {
    for (double z : {-3.1, -0.7, -0.05, 0.3, 1.2, 4.5}) {
      const double numeric = (ActivationValue(a, z + h) - ActivationValue(a, z - h)) / (2 * h);
      EXPECT_NEAR(ActivationDerivative(a, z), numeric, 1e-8) << ToString(a) << " at " << z;
    }
  }
}

TEST(Activation, ScalarValuesMatchTheirDefinitions) {
  EXPECT_DOUBLE_EQ(ActivationValue(Activation::kTanh, 0.8), std::tanh(0.8));
  EXPECT_DOUBLE_EQ(ActivationValue(Activation::kLogistic, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(ActivationValue(Activation::kLogistic, 2.0), 1.0 / (1.0 + std::exp(-2.0)));
  EXPECT_DOUBLE_EQ(ActivationValue(Activation::kLinear, -2.5), -2.5);
  EXPECT_DOUBLE_EQ(ActivationValue(Activation::kRelu, -2.5), 0.0);
  EXPECT_DOUBLE_EQ(ActivationValue(Activation::kRelu, 2.5), 2.5);
  EXPECT_DOUBLE_EQ(ActivationValue(Activation::kElliott, 3.0), 0.75);
  EXPECT_DOUBLE_EQ(ActivationValue(Activation::kElliott, -1.0), -0.5);
}

TEST(Activation, BlockApplicationMatchesScalarValuesForEveryActivation) {
  // 3 x 131 values: more than one vectorised chunk plus a ragged tail.
  Matrix z(3, 131);
  for (Eigen::Index i = 0; i < z.size(); ++i) z.data()[i] = -6.0 + 12.0 * i / (z.size() - 1.0);
  for (Activation a : kAll) {
    Matrix f = z;
    ApplyActivation(a, f);
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      const double truth = ActivationValue(a, z.data()[i]);
      EXPECT_NEAR(f.data()[i], truth, 4e-16 * std::max(1.0, std::abs(truth)))
          << ToString(a) << " at " << z.data()[i];
    }
  }
}

TEST(Activation, BlockApplicationWorksOnNonContiguousBlocks) {
  Matrix z = Matrix::Constant(5, 4, 0.4);
  ApplyActivation(Activation::kTanh, z.topRows(3));
  EXPECT_NEAR(z(0, 0), std::tanh(0.4), 1e-15);
  EXPECT_NEAR(z(2, 3), std::tanh(0.4), 1e-15);
  EXPECT_EQ(z(3, 0), 0.4);
  EXPECT_EQ(z(4, 3), 0.4);
}

TEST(Activation, DerivativeFromOutputsEqualsDerivativeAtInputs) {
  Matrix z(2, 37);
  for (Eigen::Index i = 0; i < z.size(); ++i) z.data()[i] = -4.3 + 0.117 * static_cast<double>(i);
  for (Activation a : kAll) {
    Matrix f = z;
    ApplyActivation(a, f);
    Matrix deltas = Matrix::Constant(2, 37, 1.5);
    MultiplyByDerivative(a, f, deltas);
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      EXPECT_NEAR(deltas.data()[i], 1.5 * ActivationDerivative(a, z.data()[i]), 1e-14)
          << ToString(a) << " at " << z.data()[i];
    }
  }
}

// The stated kFastTanhMaxUlp against std::tanh: an empirical specification (see the derived
// bound below, which the method guarantees), kept as a regression alarm on this platform.
TEST(FastTanh, IsWithinStatedUlpOfStdTanhOverTheWholeRange) {
  std::vector<double> x;
  for (int i = -400000; i <= 400000; ++i) x.push_back(i * 5e-5);  // dense on [-20, 20]
  for (double m = 1e-300; m < 1e3; m *= 1.07) {                    // every magnitude
    x.push_back(m);
    x.push_back(-m);
  }
  for (double edge : {0.625, std::nextafter(0.625, 0.0), 19.06, 19.1, 22.0, 700.0, 1e300}) {
    x.push_back(edge);
    x.push_back(-edge);
  }
  std::vector<double> y = x;
  FastTanh(y.data(), static_cast<Eigen::Index>(y.size()));
  double worst = 0.0;
  double worst_at = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double error = UlpError(y[i], std::tanh(x[i]));
    if (error > worst) {
      worst = error;
      worst_at = x[i];
    }
  }
  EXPECT_LE(worst, kFastTanhMaxUlp) << "worst at x = " << worst_at;
  RecordProperty("max_ulp", std::to_string(worst));
}

TEST(FastTanh, IsOddAndHandlesSpecialValues) {
  EXPECT_EQ(FastTanh(0.0), 0.0);
  EXPECT_TRUE(std::signbit(FastTanh(-0.0)));
  EXPECT_EQ(FastTanh(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_EQ(FastTanh(-std::numeric_limits<double>::infinity()), -1.0);
  EXPECT_TRUE(std::isnan(FastTanh(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(FastTanh(40.0), 1.0);
  for (double v : {1e-8, 0.3, 0.7, 2.0, 9.0}) EXPECT_EQ(FastTanh(-v), -FastTanh(v));
}

}  // namespace
}  // namespace propsense::train

namespace propsense::train {
namespace {

// One test per instruction-set kernel, so a CPU without one shows it as SKIPPED (with the
// reason) in the test log instead of passing silently.
class FastTanhKernel : public ::testing::TestWithParam<int> {};

TEST_P(FastTanhKernel, IsWithinTheStatedUlpOnRaggedLengths) {
  const int kernel = GetParam();
  static const char* const kNames[] = {"sse2", "avx2+fma", "avx512f"};
  if (!FastTanhKernelSupported(kernel)) {
    GTEST_SKIP() << "this CPU lacks " << kNames[kernel] << ": the " << kNames[kernel]
                 << " FastTanh kernel is not tested here (the dispatcher never picks it here)";
  }
  std::vector<double> x;
  for (int i = -200003; i <= 200003; ++i) x.push_back(i * 1.03e-4);  // odd count: ragged tails
  std::vector<double> y = x;
  FastTanhWithKernel(kernel, y.data(), static_cast<Eigen::Index>(y.size()));
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, UlpError(y[i], std::tanh(x[i])));
  EXPECT_LE(worst, kFastTanhMaxUlp) << "kernel " << kNames[kernel];
}

INSTANTIATE_TEST_SUITE_P(EveryInstructionSet, FastTanhKernel, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& kernel_info) {
                           return std::string(kernel_info.param == 0   ? "Sse2"
                                              : kernel_info.param == 1 ? "Avx2Fma"
                                                                : "Avx512f");
                         });

TEST(FastTanh, TheDispatcherRunsTheWidestKernelThisCpuHas) {
  std::vector<double> x;
  for (int i = -20003; i <= 20003; ++i) x.push_back(i * 1.03e-3);
  std::vector<double> dispatched = x;
  FastTanh(dispatched.data(), static_cast<Eigen::Index>(dispatched.size()));
  std::vector<double> chosen = x;
  const int kernel = FastTanhKernelName() == "avx512f" ? 2 : FastTanhKernelName() == "avx2" ? 1 : 0;
  FastTanhWithKernel(kernel, chosen.data(), static_cast<Eigen::Index>(chosen.size()));
  EXPECT_EQ(dispatched, chosen) << FastTanhKernelName();
  RecordProperty("kernel", std::string(FastTanhKernelName()));
  std::cout << "[   NOTE   ] FastTanh dispatches to the " << FastTanhKernelName() << " kernel\n";
}

// The error bound derived for the method (activation.h, tanh_kernel.inc), against the true tanh
// (tanhl in x87 extended precision, 64-bit significand: its own error is ~2^-11 of a double ulp).
// With u = 2^-53 and first-order rounding analysis of the kernel's operations:
//   - the Pade form of exp (Moshier, Cephes exp.c) on |r| <= ln2/2: 2.2e-19 relative (measured
//     in extended precision: 0.002 u), negligible;
//   - reduction r = (t - n C1) - n C2: t - n C1 exact (Cody-Waite, C1 has 22 bits), the rest
//     <= u |r| + u |n C2|, carried into tanh by |d ln tanh / dt| <= 1 / sinh(ln2/2) = 2.8 where
//     n != 0: <= 1.0 u;
//   - r P(r^2) (Horner, P2 ~ 1): <= 2.1 u; q_small: <= 3 u of a term <= 0.03 of Q;
//   - numerator 2(1 - s) + ((1 - s) q - (1 + s) r P): for n = 0 exactly -2 r P (2.1 u); for
//     n = -1 (the worst: |(1 + s) r P| up to 0.52 of a numerator >= 0.48) <= 4.5 u;
//   - denominator 2(1 + s) + ...: <= 1.2 u; the division: 0.5 u (round to nearest).
// Worst case (n = -1): 1.0 + 4.5 + 1.2 + 0.5 = 7.2 u relative, and a relative error e is at
// most e / u ulp (ulp(y) >= u |y|): the derived bound is 8 ulp of the true tanh. Measured on this
// sweep: 3.36 ulp. Against std::tanh (the other tests) add std::tanh's own error (glibc lists
// 2 ulp for double tanh; measured 2.06 here against tanhl): the stated kFastTanhMaxUlp = 4 of
// activation.h is therefore an empirical specification (the measured maximum against
// std::tanh, 4.0 on a 5.6 M-point sweep, without margin) that those tests keep as a regression
// alarm; this bound is the one the method guarantees.
constexpr double kFastTanhDerivedBoundUlp = 8.0;

TEST(FastTanh, EveryKernelIsWithinTheDerivedErrorBoundOfTheTrueTanh) {
  if (std::numeric_limits<long double>::digits < 64) {
    GTEST_SKIP() << "long double has " << std::numeric_limits<long double>::digits
                 << " significand bits here: no extended-precision reference for tanh";
  }
  std::vector<double> x;
  for (int i = -400000; i <= 400000; ++i) x.push_back(i * 5e-5);
  for (double m = 1e-300; m < 1e3; m *= 1.07) x.push_back(m);
  for (int kernel : {0, 1, 2}) {
    if (!FastTanhKernelSupported(kernel)) continue;  // reported SKIPPED by FastTanhKernel above
    std::vector<double> y = x;
    FastTanhWithKernel(kernel, y.data(), static_cast<Eigen::Index>(y.size()));
    double worst = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const long double truth = tanhl(static_cast<long double>(x[i]));
      const double rounded = static_cast<double>(truth);
      const double ulp = std::nextafter(std::abs(rounded), std::numeric_limits<double>::infinity()) -
                         std::abs(rounded);
      worst = std::max(worst, static_cast<double>(fabsl(static_cast<long double>(y[i]) - truth) / ulp));
    }
    EXPECT_LE(worst, kFastTanhDerivedBoundUlp) << "kernel " << kernel;
    RecordProperty("max_ulp_vs_true_tanh_kernel_" + std::to_string(kernel), std::to_string(worst));
  }
}

}  // namespace
}  // namespace propsense::train
