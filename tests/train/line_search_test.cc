// Line searches on one-dimensional quadratics and quartics embedded along a direction in 2-D.
#include "propsense/train/line_search.h"

#include <gtest/gtest.h>

#include <cmath>

namespace propsense::train {
namespace {

// f(x) = phi(x0) + x1^2 with phi either 3 (t - 1.5)^2 (minimum at t = 1.5) or
// (t - 2)^4 + (t - 2)^2 (minimum at t = 2).
class AlongAxis : public DifferentiableFunction {
 public:
  explicit AlongAxis(bool quartic) : quartic_(quartic) {}
  Eigen::Index num_parameters() const override { return 2; }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    const double t = x[0];
    double phi, dphi;
    if (quartic_) {
      const double u = t - 2.0;
      phi = u * u * u * u + u * u;
      dphi = 4.0 * u * u * u + 2.0 * u;
    } else {
      phi = 3.0 * (t - 1.5) * (t - 1.5);
      dphi = 6.0 * (t - 1.5);
    }
    *cost = phi + x[1] * x[1];
    if (gradient) {
      gradient->resize(2);
      (*gradient)[0] = dphi;
      (*gradient)[1] = 2.0 * x[1];
    }
    return true;
  }
  double minimiser() const { return quartic_ ? 2.0 : 1.5; }

 private:
  bool quartic_;
};

struct Outcome {
  LineSearchResult result;
  Vector x_new, gradient_new;
  double slope0 = 0.0, cost0 = 0.0;
};

Outcome Search(LineSearchType type, AlongAxis& f, const Vector& direction, double initial_step,
            const LineSearchOptions& options = {}) {
  Outcome out;
  const Vector x = Vector::Zero(2);
  Vector g0 = Vector::Zero(2);
  f.Evaluate(x, &out.cost0, &g0);
  out.slope0 = g0[0] * direction[0] + g0[1] * direction[1];
  out.result = LineSearch(type, options, f, x, direction, out.cost0, g0, initial_step, &out.x_new,
                          &out.gradient_new);
  return out;
}

void ExpectConsistent(AlongAxis& f, const Outcome& out, const Vector& direction) {
  EXPECT_EQ(out.x_new, out.result.step * direction);
  double cost = 0.0;
  Vector gradient(2);
  f.Evaluate(out.x_new, &cost, &gradient);
  EXPECT_DOUBLE_EQ(out.result.cost, cost);
  EXPECT_EQ(out.gradient_new, gradient);
  // Sufficient decrease E(a) <= E(0) + alpha a E'(0) with MATLAB's alpha = 0.001.
  EXPECT_TRUE(out.result.sufficient_decrease);
  EXPECT_LE(out.result.cost, out.cost0 + 0.001 * out.result.step * out.slope0);
}

const Vector kAxis{{1.0, 0.0}};

TEST(LineSearchType, NamesRoundTrip) {
  for (LineSearchType type : {LineSearchType::kCharalambous, LineSearchType::kBacktracking,
                              LineSearchType::kGoldenSection, LineSearchType::kBrent}) {
    EXPECT_EQ(LineSearchTypeFromString(ToString(type)), type);
    EXPECT_EQ(LineSearchTypeFromString(MatlabName(type)), type);
  }
  EXPECT_EQ(MatlabName(LineSearchType::kBrent), "srchbre");
  EXPECT_FALSE(LineSearchTypeFromString("srchhyb").has_value());
}

TEST(LineSearchOptions, DefaultsAreMatlabsAndBadValuesNameTheField) {
  const LineSearchOptions defaults;
  EXPECT_EQ(defaults.scale_tolerance, 20.0);
  EXPECT_EQ(defaults.alpha, 0.001);
  EXPECT_EQ(defaults.beta, 0.1);
  EXPECT_EQ(defaults.delta, 0.01);
  EXPECT_EQ(defaults.gamma, 0.1);
  EXPECT_EQ(defaults.bmax, 26.0);
  EXPECT_TRUE(defaults.IsValid(nullptr));
  LineSearchOptions bad;
  bad.low_limit = 0.7;  // above up_limit = 0.5
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("line_search.low_limit"), std::string::npos) << error;
}

TEST(GoldenSection, FindsTheMinimiserOfAQuadraticAndAQuarticWithinTolerance) {
  for (bool quartic : {false, true}) {
    AlongAxis f(quartic);
    const Outcome out = Search(LineSearchType::kGoldenSection, f, kAxis, 0.01);
    // tol = delta / scal_tol = 5e-4 is the final interval width.
    EXPECT_NEAR(out.result.step, f.minimiser(), 5e-4) << "quartic " << quartic;
    ExpectConsistent(f, out, kAxis);
  }
}

TEST(Brent, FindsTheMinimiserOfAQuadraticAndAQuarticWithinTolerance) {
  for (bool quartic : {false, true}) {
    AlongAxis f(quartic);
    const Outcome out = Search(LineSearchType::kBrent, f, kAxis, 0.01);
    EXPECT_NEAR(out.result.step, f.minimiser(), 5e-4) << "quartic " << quartic;
    ExpectConsistent(f, out, kAxis);
  }
}

TEST(Brent, NeedsFewerEvaluationsThanGoldenSectionOnAQuadratic) {
  AlongAxis f(false);
  const Outcome golden = Search(LineSearchType::kGoldenSection, f, kAxis, 0.01);
  const Outcome brent = Search(LineSearchType::kBrent, f, kAxis, 0.01);
  EXPECT_LT(brent.result.num_cost_evaluations, golden.result.num_cost_evaluations);
}

TEST(Charalambous, CubicInterpolationIsExactOnAQuadratic) {
  AlongAxis f(false);
  const Outcome out = Search(LineSearchType::kCharalambous, f, kAxis, 0.01);
  EXPECT_NEAR(out.result.step, 1.5, 1e-9);
  ExpectConsistent(f, out, kAxis);
}

TEST(Charalambous, MeetsTheStrongCurvatureConditionOnAQuartic) {
  AlongAxis f(true);
  const Outcome out = Search(LineSearchType::kCharalambous, f, kAxis, 0.01);
  ExpectConsistent(f, out, kAxis);
  // |E'(a)| <= beta |E'(0)| with beta = 0.1.
  EXPECT_LE(std::abs(out.gradient_new.dot(kAxis)), 0.1 * std::abs(out.slope0));
  EXPECT_GT(out.result.step, 1.0);
  EXPECT_LT(out.result.step, 3.0);
}

TEST(Backtracking, AcceptsTheUnitNewtonStepOnAQuadratic) {
  AlongAxis f(false);
  const Vector newton{{1.5, 0.0}};
  const Outcome out = Search(LineSearchType::kBacktracking, f, newton, 1.0);
  EXPECT_EQ(out.result.step, 1.0);
  EXPECT_EQ(out.result.num_cost_evaluations, 2);  // E(1), then E'(1) for the beta test
  ExpectConsistent(f, out, newton);
}

TEST(Backtracking, QuadraticInterpolationLandsOnTheMinimiserAfterAnOvershoot) {
  AlongAxis f(false);
  const Vector long_direction{{10.0, 0.0}};
  const Outcome out = Search(LineSearchType::kBacktracking, f, long_direction, 1.0);
  // phi(a) = 3 (10 a - 1.5)^2: the quadratic model through phi(0), phi'(0), phi(1) is exact.
  EXPECT_NEAR(out.result.step, 0.15, 1e-12);
  ExpectConsistent(f, out, long_direction);
}

TEST(Backtracking, ExtendsATooShortStepUntilTheBetaConditionHolds) {
  AlongAxis f(true);
  const Outcome out = Search(LineSearchType::kBacktracking, f, kAxis, 0.01);
  ExpectConsistent(f, out, kAxis);
  EXPECT_GE(out.gradient_new.dot(kAxis), 0.1 * out.slope0);  // E'(a) >= beta E'(0)
  EXPECT_GT(out.result.step, 0.5);
}

TEST(LineSearch, ReturnsAZeroStepAlongAnAscentDirection) {
  for (LineSearchType type : {LineSearchType::kCharalambous, LineSearchType::kBacktracking,
                              LineSearchType::kGoldenSection, LineSearchType::kBrent}) {
    AlongAxis f(false);
    const Vector uphill{{-1.0, 0.0}};
    const Outcome out = Search(type, f, uphill, 0.01);
    EXPECT_EQ(out.result.step, 0.0) << ToString(type);
    EXPECT_EQ(out.x_new, Vector::Zero(2));
    EXPECT_FALSE(out.result.sufficient_decrease);
  }
}

// Costs beyond t = 1 are not finite: every search must stay inside and report it saw them.
class Cliff : public AlongAxis {
 public:
  Cliff() : AlongAxis(false) {}
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    AlongAxis::Evaluate(x, cost, gradient);
    return x[0] <= 1.0;
  }
};

TEST(LineSearch, TreatsNonFiniteTrialCostsAsRejected) {
  for (LineSearchType type : {LineSearchType::kCharalambous, LineSearchType::kBacktracking,
                              LineSearchType::kGoldenSection, LineSearchType::kBrent}) {
    Cliff f;
    const Vector direction{{4.0, 0.0}};
    const Outcome out = Search(type, f, direction, 1.0);
    EXPECT_GT(out.result.step, 0.0) << ToString(type);
    EXPECT_LE(out.x_new[0], 1.0) << ToString(type);
    EXPECT_GT(out.result.num_non_finite, 0) << ToString(type);
    EXPECT_LT(out.result.cost, out.cost0);
  }
}

}  // namespace
}  // namespace propsense::train
