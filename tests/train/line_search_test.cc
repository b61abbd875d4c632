// Line searches on one-dimensional quadratics and quartics embedded along a direction in 2-D.
#include "propsense/train/line_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "train/parity/matlab_reference.h"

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

// --- The MATLAB forms (stateful overload) against the independent parity reference ---------------

// A parity reference problem (TinyProblem or a 1-D function) seen as a DifferentiableFunction, so
// libtrain and the reference search exactly the same function.
template <class Problem>
class AsFunction : public DifferentiableFunction {
 public:
  explicit AsFunction(const Problem& problem, Eigen::Index n) : problem_(problem), n_(n) {}
  Eigen::Index num_parameters() const override { return n_; }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    const Vector point = x;
    *cost = problem_.Perf(point);
    if (gradient) *gradient = problem_.Gradient(point);
    return true;
  }

 private:
  const Problem& problem_;
  Eigen::Index n_;
};

// phi(t) in one dimension (x = (t)): the quadratic 3 (t - 1.5)^2 (minimiser 1.5), the quartic
// (t - 2)^4 + (t - 2)^2 (minimiser 2), and a hilltop 10 - 0.001 t - 5 t^2 + t^4 whose start is a
// near-maximum (E(-tol) < E(0): srchgol's backward probe moves its origin), and a shelf
// 1 - t (2 - t) up to t = 2, then flat at E(0) = 1 (a far first trial then sees E(b) == E(a),
// R2012b srchcha's extra stop; NNT 4's sections on).
struct OneDimensional {
  enum Kind { kQuadratic, kQuartic, kHilltop, kShelf } kind;
  double Value(double t, double* derivative) const {
    switch (kind) {
      case kQuadratic:
        *derivative = 6.0 * (t - 1.5);
        return 3.0 * (t - 1.5) * (t - 1.5);
      case kQuartic: {
        const double u = t - 2.0;
        *derivative = 4.0 * u * u * u + 2.0 * u;
        return u * u * u * u + u * u;
      }
      case kHilltop:
        *derivative = -0.001 - 10.0 * t + 4.0 * t * t * t;
        return 10.0 - 0.001 * t - 5.0 * t * t + t * t * t * t;
      case kShelf:
        *derivative = t < 2.0 ? 2.0 * t - 2.0 : 0.0;
        return t < 2.0 ? 1.0 - t * (2.0 - t) : 1.0;
    }
    return 0.0;
  }
  double Perf(const Vector& x) const {
    double unused = 0.0;
    return Value(x[0], &unused);
  }
  Vector Gradient(const Vector& x) const {
    Vector g(1);
    Value(x[0], &g[0]);
    return g;
  }
};

// The parity fixture's network problem: 1-2-1 (or 2-3-1) tansig/purelin on eight samples of
// 0.8 sin(3u) + 0.1 u^2, from the fixture's weights 0.9 sin(1.7 i + 0.3).
parity::TinyProblem ParityProblem(int inputs, int hidden, Vector* x0) {
  parity::TinyProblem problem;
  problem.inputs = inputs;
  problem.hidden = hidden;
  problem.outputs = 1;
  const int samples = 8;
  problem.p.resize(inputs, samples);
  problem.t.resize(1, samples);
  for (int q = 0; q < samples; ++q) {
    const double u = -1.0 + 2.0 * q / (samples - 1);
    for (int j = 0; j < inputs; ++j) problem.p(j, q) = j == 0 ? u : std::cos(2.0 * u + j);
    problem.t(0, q) = 0.8 * std::sin(3.0 * u) + 0.1 * u * u;
  }
  x0->resize(problem.num_parameters());
  for (Eigen::Index i = 0; i < x0->size(); ++i) {
    (*x0)[i] = 0.9 * std::sin(1.7 * static_cast<double>(i) + 0.3);
  }
  return problem;
}

struct MatlabCase {
  LineSearchType type;
  parity::Search reference;
  LineSearchOptions::MatlabRelease release;
  std::string name;
};
std::vector<MatlabCase> MatlabCases() {
  using R = LineSearchOptions::MatlabRelease;
  return {{LineSearchType::kCharalambous, parity::Search::kCha, R::kR2012b, "srchcha"},
          {LineSearchType::kCharalambous, parity::Search::kCha2002, R::kNnt4, "srchcha NNT 4"},
          {LineSearchType::kBacktracking, parity::Search::kBac, R::kR2012b, "srchbac"},
          {LineSearchType::kGoldenSection, parity::Search::kGol, R::kR2012b, "srchgol"},
          {LineSearchType::kBrent, parity::Search::kBre, R::kR2012b, "srchbre"}};
}

constexpr double kParityTolerance = 1e-12;

double Relative(double got, double want) {
  return std::abs(got - want) / std::max(1.0, std::abs(want));
}

// One call of libtrain's MATLAB form and of the reference from the same state; every output
// (step, cost, gradient, delta, tol) agrees to 1e-12 (relative to max(1, |value|)). Returns
// libtrain's result.
template <class Problem>
LineSearchResult ExpectSameCall(const MatlabCase& c, const Problem& problem, const Vector& x,
                                const Vector& d, LineSearchState* state,
                                const std::string& where, double alpha = 0.001,
                                double beta = 0.1) {
  AsFunction<Problem> f(problem, x.size());
  LineSearchOptions options;
  options.matlab_release = c.release;
  options.alpha = alpha;
  options.beta = beta;
  parity::LineParams params;
  params.alpha = alpha;
  params.beta = beta;
  const double cost0 = problem.Perf(x);
  const Vector g0 = problem.Gradient(x);
  // Reference, on copies of the state.
  Vector g_ref = g0;
  double perf_ref = cost0, delta_ref = state->delta, tol_ref = state->tolerance;
  const double a_ref = parity::RunSearch(c.reference, problem, x, d, &g_ref, &perf_ref, g0.dot(d),
                                         &delta_ref, &tol_ref, state->cost_change, params);
  Vector x_new, g_new;
  const LineSearchResult got = LineSearch(c.type, options, f, x, d, cost0, g0, state, &x_new,
                                          &g_new);
  const std::string label = c.name + " " + where;
  EXPECT_LE(Relative(got.step, a_ref), kParityTolerance) << label << ": step " << got.step
                                                         << " vs " << a_ref;
  EXPECT_LE(Relative(got.cost, perf_ref), kParityTolerance) << label << ": cost";
  EXPECT_LE((g_new - g_ref).lpNorm<Eigen::Infinity>(),
            kParityTolerance * std::max(1.0, g_ref.lpNorm<Eigen::Infinity>()))
      << label << ": gradient";
  EXPECT_LE(Relative(state->delta, delta_ref), kParityTolerance) << label << ": delta";
  EXPECT_LE(Relative(state->tolerance, tol_ref), kParityTolerance) << label << ": tol";
  // The trainer's new weights are x + a d; cost and gradient are those of x + (offset + a) d.
  EXPECT_LE((x_new - (x + got.step * d)).lpNorm<Eigen::Infinity>(), 0.0) << label;
  const Vector evaluated_at = x + (got.origin_offset + got.step) * d;
  EXPECT_LE(Relative(got.cost, problem.Perf(evaluated_at)), 1e-14) << label;
  return got;
}

TEST(MatlabLineSearch, StartStateIsMatlabsInitialDeltaAndTol) {
  LineSearchOptions options;
  options.delta = 0.02;
  options.scale_tolerance = 40.0;
  const LineSearchState state = LineSearchState::Start(options);
  EXPECT_EQ(state.delta, 0.02);
  EXPECT_EQ(state.tolerance, 0.02 / 40.0);
  LineSearchState s = state;
  s.Restart(3.0);
  EXPECT_EQ(s.cost_change, 3.0);
  s.Advance(2.5);
  EXPECT_EQ(s.cost_change, -0.5);
  EXPECT_EQ(s.previous_cost, 2.5);
}

// Single calls from varied states on the parity networks: directions of three lengths (short,
// about right, far too long) along -g, ch_perf values that make each first-trial rule decide
// (0: delta; perf: 2 perf / |E'(0)|; a small negative change; a huge change whose first trial
// overshoots, so that the sectioning stages run), MATLAB's alpha and beta and a strict pair
// (alpha 0.4, beta 0.5) under which sufficient decrease is rarely met at once.
TEST(MatlabLineSearch, EachSearchMatchesTheReferenceCallByCallOnTheParityNetworks) {
  for (const auto& [inputs, hidden] : {std::pair{1, 2}, std::pair{2, 3}}) {
    Vector x0;
    const parity::TinyProblem problem = ParityProblem(inputs, hidden, &x0);
    const Vector g0 = problem.Gradient(x0);
    const double perf0 = problem.Perf(x0);
    for (const MatlabCase& c : MatlabCases()) {
      int positive_steps = 0;
      for (double length : {0.05, 1.0, 20.0}) {
        for (double ch_perf : {0.0, perf0, -1e-3, 50.0 * perf0}) {
          for (const auto& [delta, alpha, beta] :
               {std::tuple{0.01, 0.001, 0.1}, std::tuple{0.3, 0.001, 0.1},
                std::tuple{0.01, 0.4, 0.5}}) {
            LineSearchState state = LineSearchState::Start(LineSearchOptions{});
            state.delta = delta;
            state.tolerance = delta / 20.0;
            state.cost_change = ch_perf;
            const Vector d = -length * g0 / g0.norm();
            const std::string where = std::to_string(inputs) + "-" + std::to_string(hidden) +
                                      "-1 length " + std::to_string(length) + " ch_perf " +
                                      std::to_string(ch_perf) + " delta " +
                                      std::to_string(delta) + " alpha " + std::to_string(alpha);
            const LineSearchResult r =
                ExpectSameCall(c, problem, x0, d, &state, where, alpha, beta);
            positive_steps += r.step > 0.0 ? 1 : 0;
          }
        }
      }
      EXPECT_GT(positive_steps, 0) << c.name << " must make progress in some case";
    }
  }
}

// A run of searches along steepest descent with the state carried as a trainer carries it
// (Restart at the first epoch, Advance after), each call checked against the reference from the
// same state: the carried delta and tol, and ch_perf, drive later calls.
TEST(MatlabLineSearch, CarriedStateMatchesTheReferenceOverTenSteepestDescentEpochs) {
  Vector x0;
  const parity::TinyProblem problem = ParityProblem(1, 2, &x0);
  for (const MatlabCase& c : MatlabCases()) {
    LineSearchState state = LineSearchState::Start(LineSearchOptions{});
    Vector x = x0;
    for (int epoch = 0; epoch < 10; ++epoch) {
      const double perf = problem.Perf(x);
      if (epoch == 0) {
        state.Restart(perf);
      } else {
        state.Advance(perf);
      }
      const Vector g = problem.Gradient(x);
      if (g.norm() == 0.0) break;
      const Vector d = -g / g.norm();
      const LineSearchResult r =
          ExpectSameCall(c, problem, x, d, &state, "epoch " + std::to_string(epoch));
      x += r.step * d;
    }
    EXPECT_LT(problem.Perf(x), problem.Perf(x0)) << c.name;
  }
}

// The 1-D functions: the reference agrees call by call, and the analytic facts hold.
TEST(MatlabLineSearch, EachSearchMatchesTheReferenceOnOneDimensionalFunctions) {
  for (OneDimensional::Kind kind : {OneDimensional::kQuadratic, OneDimensional::kQuartic,
                                    OneDimensional::kHilltop, OneDimensional::kShelf}) {
    const OneDimensional phi{kind};
    const Vector x = Vector::Zero(1);
    for (const MatlabCase& c : MatlabCases()) {
      for (double ch_perf : {0.0, phi.Perf(x), -0.05, 100.0}) {
        for (double length : {1.0, 0.1, 3.0}) {
          for (const auto& [alpha, beta] : {std::pair{0.001, 0.1}, std::pair{0.4, 0.5}}) {
            LineSearchState state = LineSearchState::Start(LineSearchOptions{});
            state.cost_change = ch_perf;
            const Vector d = Vector::Constant(1, length);
            ExpectSameCall(c, phi, x, d, &state,
                           "kind " + std::to_string(static_cast<int>(kind)) + " ch_perf " +
                               std::to_string(ch_perf) + " length " + std::to_string(length) +
                               " alpha " + std::to_string(alpha),
                           alpha, beta);
          }
        }
      }
    }
  }
}

// On the quadratic 3 (t - 1.5)^2 srchcha's cubic is exact: from the first trial delta = 0.01
// the step grows by 3 while E' < 0 (0.03, ..., 2.43), and one cubic through (0.81, 2.43) lands on
// 1.5, where E' = 0 ends the search. srchbac accepts the unit Newton step; srchbre's parabola and
// srchgol's sections end within tol of 1.5.
TEST(MatlabLineSearch, QuadraticMinimiserIsFound) {
  const OneDimensional phi{OneDimensional::kQuadratic};
  AsFunction<OneDimensional> f(phi, 1);
  const Vector x = Vector::Zero(1);
  const Vector g0 = phi.Gradient(x);
  const LineSearchOptions options;
  Vector x_new, g_new;
  {
    LineSearchState state = LineSearchState::Start(options);
    const LineSearchResult r = LineSearch(LineSearchType::kCharalambous, options, f, x,
                                          Vector::Ones(1), phi.Perf(x), g0, &state, &x_new,
                                          &g_new);
    EXPECT_NEAR(r.step, 1.5, 1e-12);
    EXPECT_NEAR(g_new[0], 0.0, 1e-11);
    EXPECT_EQ(state.delta, r.step);  // max(a, 0.01)
    EXPECT_EQ(state.tolerance, r.step / 20.0);
  }
  {
    LineSearchState state = LineSearchState::Start(options);
    const LineSearchResult r = LineSearch(LineSearchType::kBacktracking, options, f, x,
                                          Vector::Constant(1, 1.5), phi.Perf(x), g0, &state,
                                          &x_new, &g_new);
    EXPECT_EQ(r.step, 1.0);
    EXPECT_EQ(x_new[0], 1.5);
  }
  for (LineSearchType type : {LineSearchType::kGoldenSection, LineSearchType::kBrent}) {
    LineSearchState state = LineSearchState::Start(options);
    const double tol = state.tolerance;
    const LineSearchResult r =
        LineSearch(type, options, f, x, Vector::Ones(1), phi.Perf(x), g0, &state, &x_new, &g_new);
    EXPECT_NEAR(r.step, 1.5, 1.5) << ToString(type);  // inside the located interval
    EXPECT_LE(r.cost, phi.Perf(x) + options.alpha * r.step * g0[0]) << ToString(type);
    EXPECT_GT(tol, 0.0);
  }
}

// srchcha's first trial is max(delta, |2 ch_perf / E'(0)|): with ch_perf = E(0) = 6.75 and
// E'(0) = -9 that is 1.5, the minimiser itself, accepted with one evaluation (plus none for the
// returned point, whose gradient the trial already gave).
TEST(MatlabLineSearch, CharalambousFirstTrialUsesTheCarriedCostChange) {
  const OneDimensional phi{OneDimensional::kQuadratic};
  AsFunction<OneDimensional> f(phi, 1);
  const Vector x = Vector::Zero(1);
  LineSearchState state = LineSearchState::Start(LineSearchOptions{});
  state.Restart(phi.Perf(x));
  Vector x_new, g_new;
  const LineSearchResult r = LineSearch(LineSearchType::kCharalambous, LineSearchOptions{}, f, x,
                                        Vector::Ones(1), phi.Perf(x), phi.Gradient(x), &state,
                                        &x_new, &g_new);
  EXPECT_EQ(r.step, 1.5);
  EXPECT_EQ(r.num_cost_evaluations, 1);
  EXPECT_EQ(r.num_gradient_evaluations, 1);
}

// On the hilltop E(-tol) < E(0), so srchgol moves its origin to -tol d; libtrain reports the
// offset, and the cost returned is that of -tol + a.
TEST(MatlabLineSearch, GoldenSectionReportsItsMovedOrigin) {
  const OneDimensional phi{OneDimensional::kHilltop};
  AsFunction<OneDimensional> f(phi, 1);
  const Vector x = Vector::Zero(1);
  LineSearchState state = LineSearchState::Start(LineSearchOptions{});
  const double tol = state.tolerance;
  ASSERT_LT(phi.Perf(Vector::Constant(1, -tol)), phi.Perf(x));
  Vector x_new, g_new;
  const LineSearchResult r = LineSearch(LineSearchType::kGoldenSection, LineSearchOptions{}, f,
                                        x, Vector::Ones(1), phi.Perf(x), phi.Gradient(x), &state,
                                        &x_new, &g_new);
  EXPECT_EQ(r.origin_offset, -tol);
  EXPECT_EQ(x_new[0], r.step);
  EXPECT_DOUBLE_EQ(r.cost, phi.Perf(Vector::Constant(1, r.step - tol)));
}

// On the shelf, a first trial at b = |2 ch_perf / E'(0)| = 100 sees E(b) == E(0): R2012b's
// srchcha stops there and returns b (a step with no decrease, as MATLAB does); NNT 4's has no
// such stop and sections [0, b] (its points on the shelf move a up) until b - a <= tol, ending
// at b as well.
TEST(MatlabLineSearch, CharalambousEqualCostStopIsR2012bOnly) {
  const OneDimensional phi{OneDimensional::kShelf};
  AsFunction<OneDimensional> f(phi, 1);
  const Vector x = Vector::Zero(1);
  for (auto release : {LineSearchOptions::MatlabRelease::kR2012b,
                       LineSearchOptions::MatlabRelease::kNnt4}) {
    LineSearchOptions options;
    options.matlab_release = release;
    LineSearchState state = LineSearchState::Start(options);
    state.cost_change = 100.0;
    Vector x_new, g_new;
    const LineSearchResult r = LineSearch(LineSearchType::kCharalambous, options, f, x,
                                          Vector::Ones(1), phi.Perf(x), phi.Gradient(x), &state,
                                          &x_new, &g_new);
    if (release == LineSearchOptions::MatlabRelease::kR2012b) {
      EXPECT_EQ(r.step, 100.0);
      EXPECT_EQ(r.cost, 1.0);
      EXPECT_EQ(r.num_cost_evaluations, 1);
    } else {
      EXPECT_EQ(r.step, 100.0);
      EXPECT_GT(r.num_cost_evaluations, 5);
    }
  }
}

// The original overload ignores the MATLAB release setting (bit for bit).
TEST(MatlabLineSearch, OriginalOverloadIgnoresTheReleaseSetting) {
  for (LineSearchType type : {LineSearchType::kCharalambous, LineSearchType::kBacktracking,
                              LineSearchType::kGoldenSection, LineSearchType::kBrent}) {
    AlongAxis f(true);
    LineSearchOptions nnt4;
    nnt4.matlab_release = LineSearchOptions::MatlabRelease::kNnt4;
    const Outcome a = Search(type, f, kAxis, 0.01);
    const Outcome b = Search(type, f, kAxis, 0.01, nnt4);
    EXPECT_EQ(a.result.step, b.result.step) << ToString(type);
    EXPECT_EQ(a.result.num_cost_evaluations, b.result.num_cost_evaluations);
  }
}

// An ascent direction: no search, step 0, start point and gradient returned, state kept.
TEST(MatlabLineSearch, AscentDirectionGivesAZeroStepAndKeepsTheState) {
  for (const MatlabCase& c : MatlabCases()) {
    AlongAxis f(false);
    LineSearchOptions options;
    options.matlab_release = c.release;
    LineSearchState state = LineSearchState::Start(options);
    const Vector x = Vector::Zero(2);
    Vector g0(2);
    double cost0 = 0.0;
    f.Evaluate(x, &cost0, &g0);
    Vector x_new, g_new;
    const LineSearchResult r = LineSearch(c.type, options, f, x, Vector{{-1.0, 0.0}}, cost0, g0,
                                          &state, &x_new, &g_new);
    EXPECT_EQ(r.step, 0.0) << c.name;
    EXPECT_EQ(x_new, x);
    EXPECT_EQ(g_new, g0);
    EXPECT_EQ(state.delta, 0.01);
  }
}

// Non-finite trial costs (beyond t = 1 here) count as +infinity in the MATLAB forms too: every
// search ends inside, below E(0), and reports the points it rejected.
TEST(MatlabLineSearch, TreatsNonFiniteTrialCostsAsRejected) {
  for (const MatlabCase& c : MatlabCases()) {
    for (double ch_perf : {0.0, 20.0}) {
      Cliff f;
      LineSearchOptions options;
      options.matlab_release = c.release;
      LineSearchState state = LineSearchState::Start(options);
      state.cost_change = ch_perf;
      const Vector x = Vector::Zero(2);
      const Vector direction{{4.0, 0.0}};
      Vector g0(2);
      double cost0 = 0.0;
      f.Evaluate(x, &cost0, &g0);
      Vector x_new, g_new;
      const LineSearchResult r =
          LineSearch(c.type, options, f, x, direction, cost0, g0, &state, &x_new, &g_new);
      EXPECT_GT(r.step, 0.0) << c.name << " ch_perf " << ch_perf;
      EXPECT_LE(x_new[0], 1.0) << c.name << " ch_perf " << ch_perf;
      EXPECT_LT(r.cost, cost0) << c.name << " ch_perf " << ch_perf;
      EXPECT_TRUE(std::isfinite(g_new[0])) << c.name;
      if (ch_perf > 0.0) {  // the first trial lies beyond the cliff
        EXPECT_GT(r.num_non_finite, 0) << c.name;
      }
    }
  }
}

}  // namespace
}  // namespace propsense::train
