// Minimize: names, option checks, dispatch, and the behaviour every trainer shares through the
// epoch driver (stopping reasons, validation stopping with best-iterate restore, user stop,
// non-finite costs), run for all fourteen algorithms.
#include "propsense/train/minimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "train/test_functions.h"

namespace propsense::train {
namespace {

using testing::QuadraticResiduals;
using testing::RosenbrockResiduals;
using testing::WoodResiduals;

const std::vector<Algorithm> kAllAlgorithms = {
    Algorithm::kGradientDescent,
    Algorithm::kGradientDescentMomentum,
    Algorithm::kGradientDescentAdaptive,
    Algorithm::kGradientDescentAdaptiveMomentum,
    Algorithm::kRprop,
    Algorithm::kConjugateGradientFletcherReeves,
    Algorithm::kConjugateGradientPolakRibiere,
    Algorithm::kConjugateGradientPowellBeale,
    Algorithm::kScaledConjugateGradient,
    Algorithm::kOneStepSecant,
    Algorithm::kLevenbergMarquardt,
    Algorithm::kBayesianRegularization,
    Algorithm::kBfgs,
    Algorithm::kLbfgs,
};

std::string Name(const ::testing::TestParamInfo<Algorithm>& info) {
  return std::string(ToString(info.param));
}

MinimizerOptions OptionsFor(Algorithm algorithm) {
  MinimizerOptions options;
  options.algorithm = algorithm;
  // Plain GD at MATLAB's lr = 0.01 diverges on Rosenbrock from (-1.2, 1); these shared tests
  // use a stable rate.
  options.gradient_descent.learning_rate = 1e-3;
  return options;
}

TEST(Algorithm, NamesRoundTripThroughShortAndMatlabNames) {
  for (Algorithm algorithm : kAllAlgorithms) {
    EXPECT_EQ(AlgorithmFromString(ToString(algorithm)), algorithm);
    EXPECT_EQ(AlgorithmFromString(MatlabName(algorithm)), algorithm);
  }
  EXPECT_EQ(MatlabName(Algorithm::kScaledConjugateGradient), "trainscg");
  EXPECT_EQ(ToString(Algorithm::kLevenbergMarquardt), "lm");
  EXPECT_FALSE(AlgorithmFromString("trainxyz").has_value());
  EXPECT_TRUE(NeedsLeastSquares(Algorithm::kBayesianRegularization));
  EXPECT_FALSE(NeedsLeastSquares(Algorithm::kBfgs));
}

TEST(Algorithm, DefaultsFollowTheMatlabTable) {
  EXPECT_EQ(DefaultMinGradient(Algorithm::kConjugateGradientPowellBeale), 1e-10);
  EXPECT_EQ(DefaultMinGradient(Algorithm::kScaledConjugateGradient), 1e-6);
  EXPECT_EQ(DefaultMinGradient(Algorithm::kLevenbergMarquardt), 1e-7);
  EXPECT_EQ(DefaultMinGradient(Algorithm::kRprop), 1e-5);
  EXPECT_EQ(DefaultMinGradient(Algorithm::kOneStepSecant), 1e-10);
  EXPECT_EQ(DefaultMaxFail(Algorithm::kBayesianRegularization), 0);
  EXPECT_EQ(DefaultMaxFail(Algorithm::kLevenbergMarquardt), 6);
  EXPECT_EQ(DefaultLineSearch(Algorithm::kConjugateGradientFletcherReeves),
            LineSearchType::kCharalambous);
  EXPECT_EQ(DefaultLineSearch(Algorithm::kBfgs), LineSearchType::kBacktracking);
  EXPECT_FALSE(DefaultLineSearch(Algorithm::kScaledConjugateGradient).has_value());
}

TEST(MinimizerOptions, Legacy2002PresetChangesTheCgFamilyAndTheLevenbergMarquardtForm) {
  const MinimizerOptions cgp = MatlabLegacy2002Options(Algorithm::kConjugateGradientPolakRibiere);
  EXPECT_EQ(cgp.algorithm, Algorithm::kConjugateGradientPolakRibiere);
  EXPECT_EQ(cgp.stopping.max_epochs, 100);
  EXPECT_EQ(cgp.stopping.min_gradient, 1e-6);
  EXPECT_EQ(cgp.stopping.max_fail, 6);
  EXPECT_EQ(cgp.line_search_options.matlab_release, LineSearchOptions::MatlabRelease::kNnt4);
  EXPECT_EQ(MinimizerOptions{}.line_search_options.matlab_release,
            LineSearchOptions::MatlabRelease::kR2012b);
  EXPECT_EQ(MatlabLegacy2002Options(Algorithm::kLevenbergMarquardt).levenberg_marquardt.release,
            LevenbergMarquardtRelease::kLegacy);
  EXPECT_EQ(MinimizerOptions{}.levenberg_marquardt.release, LevenbergMarquardtRelease::kR2012b);
  const MinimizerOptions scg = MatlabLegacy2002Options(Algorithm::kScaledConjugateGradient);
  EXPECT_EQ(scg.stopping.max_epochs, 1000);
  EXPECT_FALSE(scg.stopping.min_gradient.has_value());
}

TEST(MinimizerOptions, Matlab2008PresetChangesOnlyTheLevenbergMarquardtForm) {
  for (Algorithm algorithm : {Algorithm::kLevenbergMarquardt, Algorithm::kBayesianRegularization,
                              Algorithm::kConjugateGradientFletcherReeves}) {
    const MinimizerOptions m2008 = Matlab2008Options(algorithm);
    EXPECT_EQ(m2008.algorithm, algorithm);
    EXPECT_EQ(m2008.levenberg_marquardt.release, LevenbergMarquardtRelease::kLegacy);
    EXPECT_EQ(m2008.line_search_options.matlab_release, LineSearchOptions::MatlabRelease::kR2012b);
    EXPECT_EQ(m2008.stopping.max_epochs, 1000);
    EXPECT_FALSE(m2008.stopping.max_fail.has_value());
    EXPECT_FALSE(m2008.stopping.min_gradient.has_value());
  }
}

TEST(MinimizerOptions, InvalidOptionsNameTheField) {
  struct Case {
    MinimizerOptions options;
    std::string field;
  };
  std::vector<Case> cases;
  {
    MinimizerOptions o;
    o.stopping.max_epochs = -1;
    cases.push_back({o, "stopping.max_epochs"});
  }
  {
    MinimizerOptions o;
    o.scg.sigma = 0.0;
    cases.push_back({o, "scg.sigma"});
  }
  {
    MinimizerOptions o;
    o.algorithm = Algorithm::kGradientDescent;
    o.gradient_descent.learning_rate = -1.0;
    cases.push_back({o, "gradient_descent.learning_rate"});
  }
  {
    MinimizerOptions o;
    o.algorithm = Algorithm::kRprop;
    o.rprop.delta_decrease = 1.5;
    cases.push_back({o, "rprop.delta_decrease"});
  }
  {
    MinimizerOptions o;
    o.algorithm = Algorithm::kConjugateGradientPolakRibiere;
    o.line_search_options.alpha = 0.5;  // must be < beta = 0.1
    cases.push_back({o, "line_search.alpha"});
  }
  {
    MinimizerOptions o;
    o.algorithm = Algorithm::kLevenbergMarquardt;
    o.levenberg_marquardt.mu_increase = 0.5;
    cases.push_back({o, "levenberg_marquardt.mu_increase"});
  }
  {
    MinimizerOptions o;
    o.algorithm = Algorithm::kLbfgs;
    o.lbfgs.history = 0;
    cases.push_back({o, "lbfgs.history"});
  }
  for (const Case& c : cases) {
    std::string error;
    EXPECT_FALSE(c.options.IsValid(&error));
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    RosenbrockResiduals f;
    Vector x = RosenbrockResiduals::Start();
    const TrainingSummary summary = Minimize(f, c.options, &x);
    EXPECT_EQ(summary.stop_reason, StopReason::kInvalidOptions);
    EXPECT_NE(summary.message.find(c.field), std::string::npos) << summary.message;
    EXPECT_EQ(x, RosenbrockResiduals::Start());
    EXPECT_EQ(f.num_evaluations, 0);
  }
}

TEST(Minimize, LevenbergMarquardtRejectsAFunctionWithoutNormalEquations) {
  testing::Rosenbrock f;
  Vector x{{-1.2, 1.0}};
  MinimizerOptions options;
  options.algorithm = Algorithm::kLevenbergMarquardt;
  const TrainingSummary summary = Minimize(f, options, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kInvalidOptions);
  EXPECT_NE(summary.message.find("LeastSquaresFunction"), std::string::npos);
}

TEST(Minimize, RejectsAStartingPointOfTheWrongSize) {
  RosenbrockResiduals f;
  Vector x(3);
  x.setZero();
  const TrainingSummary summary = Minimize(f, MinimizerOptions{}, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kInvalidOptions);
}

// The test functions' gradients against central differences, and the residual forms'
// normal equations against J^T J / J^T r built from the same differences.
void ExpectGradientMatchesCentralDifferences(DifferentiableFunction& f, const Vector& x) {
  double cost = 0.0;
  Vector gradient(x.size());
  ASSERT_TRUE(f.Evaluate(x, &cost, &gradient));
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
    Vector plus = x, minus = x;
    plus[i] += h;
    minus[i] -= h;
    double cost_plus = 0.0, cost_minus = 0.0;
    f.Evaluate(plus, &cost_plus, nullptr);
    f.Evaluate(minus, &cost_minus, nullptr);
    EXPECT_NEAR(gradient[i], (cost_plus - cost_minus) / (2.0 * h),
                1e-6 * std::max(1.0, std::abs(gradient[i])));
  }
}

TEST(TestFunctions, GradientsMatchCentralDifferencesAndMinimaAreZero) {
  testing::Rosenbrock rosenbrock;
  testing::Wood wood;
  testing::Quadratic quadratic;
  RosenbrockResiduals rosenbrock_ls;
  WoodResiduals wood_ls;
  QuadraticResiduals quadratic_ls;
  testing::ExponentialRegression regression;
  ExpectGradientMatchesCentralDifferences(rosenbrock, Vector{{-1.2, 1.0}});
  ExpectGradientMatchesCentralDifferences(wood, Vector{{-3.0, -1.0, -3.0, -1.0}});
  ExpectGradientMatchesCentralDifferences(quadratic, Vector::Zero(10));
  ExpectGradientMatchesCentralDifferences(rosenbrock_ls, Vector{{-1.2, 1.0}});
  ExpectGradientMatchesCentralDifferences(wood_ls, Vector{{-3.0, -1.0, -3.0, -1.0}});
  ExpectGradientMatchesCentralDifferences(quadratic_ls, Vector::Ones(10));
  ExpectGradientMatchesCentralDifferences(regression, testing::ExponentialRegression::Start());
  // Scalar and residual forms agree: f = m * cost.
  for (const Vector& x : {Vector{{-1.2, 1.0}}, Vector{{0.3, -0.7}}}) {
    double f = 0.0, c = 0.0;
    rosenbrock.Evaluate(x, &f, nullptr);
    rosenbrock_ls.Evaluate(x, &c, nullptr);
    EXPECT_NEAR(f, 2.0 * c, 1e-12 * f);
  }
  const Vector w{{-3.0, -1.0, -3.0, -1.0}};
  double f = 0.0, c = 0.0;
  wood.Evaluate(w, &f, nullptr);
  wood_ls.Evaluate(w, &c, nullptr);
  EXPECT_NEAR(f, 6.0 * c, 1e-12 * f);
  EXPECT_NEAR(f, 19192.0, 1e-9);  // MGH (1981): f(x0) = 19192 for Wood
  wood.Evaluate(Vector::Ones(4), &f, nullptr);
  EXPECT_EQ(f, 0.0);
  quadratic.Evaluate(quadratic.minimiser(), &f, nullptr);
  EXPECT_EQ(f, 0.0);
  // Normal equations: J^T r = m/2 * gradient.
  double sum_squared = 0.0;
  Vector jt_r, gradient(4);
  Matrix jt_j;
  wood_ls.EvaluateNormalEquations(w, &sum_squared, &jt_r, &jt_j);
  wood_ls.Evaluate(w, &c, &gradient);
  EXPECT_NEAR(sum_squared, 6.0 * c, 1e-9);
  EXPECT_LT((jt_r - 3.0 * gradient).norm(), 1e-9 * jt_r.norm());
  EXPECT_LT((jt_j - jt_j.transpose()).norm(), 1e-12);
}

class EveryAlgorithm : public ::testing::TestWithParam<Algorithm> {};

// Validation costs by epoch: best at epoch 2; epoch 3 equals it (no count), epoch 4 rises
// (1 failure), epoch 5 equals the best again (still 1), epoch 6 rises (2 failures) -> stop.
TEST_P(EveryAlgorithm, StopsOnValidationAfterExactlyMaxFailRisesAndRestoresTheBestIterate) {
  RosenbrockResiduals f;
  Vector x = RosenbrockResiduals::Start();
  MinimizerOptions options = OptionsFor(GetParam());
  options.stopping.max_fail = 2;
  const std::vector<double> validation = {5.0, 4.0, 3.0, 3.0, 3.5, 3.0, 3.6, 3.7, 3.8, 3.9};
  std::vector<Vector> seen;
  TrainingHooks hooks;
  hooks.validation_cost = [&](const Eigen::Ref<const Vector>& at) {
    seen.emplace_back(at);
    return validation.at(seen.size() - 1);
  };
  const TrainingSummary summary = Minimize(f, options, &x, hooks);
  ASSERT_EQ(summary.stop_reason, StopReason::kMaxFail) << summary.BriefReport();
  EXPECT_EQ(summary.epochs, 6);
  EXPECT_EQ(summary.best_epoch, 2);
  EXPECT_EQ(summary.best_validation_cost, 3.0);
  ASSERT_EQ(summary.record.size(), 7u);
  const std::vector<int> failures = {0, 0, 0, 0, 1, 1, 2};
  for (size_t k = 0; k < failures.size(); ++k) {
    EXPECT_EQ(summary.record[k].validation_failures, failures[k]) << "epoch " << k;
    EXPECT_EQ(summary.record[k].epoch, static_cast<int>(k));
  }
  EXPECT_EQ(x, seen[2]);
  EXPECT_EQ(summary.final_cost, summary.record[2].cost);
  EXPECT_NE(seen[2], seen[6]);  // the weights did move after the best epoch
}

TEST_P(EveryAlgorithm, StopsWhenTheHookAsksAndFiresOncePerEpoch) {
  RosenbrockResiduals f;
  Vector x = RosenbrockResiduals::Start();
  std::vector<int> epochs;
  TrainingHooks hooks;
  hooks.on_epoch = [&](const EpochRecord& record) {
    epochs.push_back(record.epoch);
    EXPECT_TRUE(std::isfinite(record.cost));
    EXPECT_TRUE(std::isfinite(record.gradient_norm));
    return record.epoch < 3;
  };
  const TrainingSummary summary = Minimize(f, OptionsFor(GetParam()), &x, hooks);
  EXPECT_EQ(summary.stop_reason, StopReason::kUserRequest) << summary.BriefReport();
  EXPECT_EQ(epochs, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(summary.epochs, 3);
  EXPECT_EQ(summary.algorithm, MatlabName(GetParam()));
  EXPECT_GT(summary.num_cost_evaluations, 0);
}

TEST_P(EveryAlgorithm, StopsAtMaxEpochs) {
  WoodResiduals f;
  Vector x = WoodResiduals::Start();
  MinimizerOptions options = OptionsFor(GetParam());
  options.stopping.max_epochs = 4;
  // traingdm's first step is the full -lr g (MATLAB R2012b), and the momentum carries it on:
  // at lr = 1e-3 Wood's cost rises over four epochs (3199 -> 4904); 1e-4 lowers it.
  options.gradient_descent.learning_rate = 1e-4;
  const TrainingSummary summary = Minimize(f, options, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kMaxEpochs) << summary.BriefReport();
  EXPECT_EQ(summary.epochs, 4);
  EXPECT_EQ(summary.record.size(), 5u);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
}

TEST_P(EveryAlgorithm, StopsAtTheGoal) {
  QuadraticResiduals f;
  Vector x = Vector::Zero(10);
  MinimizerOptions options = OptionsFor(GetParam());
  double initial = 0.0;
  f.Evaluate(x, &initial, nullptr);
  options.stopping.goal = 0.5 * initial;
  options.gradient_descent.learning_rate = 0.01;
  const TrainingSummary summary = Minimize(f, options, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kGoal) << summary.BriefReport();
  EXPECT_LE(summary.final_cost, options.stopping.goal);
  EXPECT_GT(summary.record[summary.record.size() - 2].cost, options.stopping.goal);
}

TEST_P(EveryAlgorithm, StopsAtTheMinimumGradient) {
  QuadraticResiduals f;
  Vector x = Vector::Zero(10);
  MinimizerOptions options = OptionsFor(GetParam());
  options.stopping.min_gradient = 0.05;
  options.stopping.max_epochs = 100000;
  options.gradient_descent.learning_rate = 0.1;
  const TrainingSummary summary = Minimize(f, options, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient) << summary.BriefReport();
  EXPECT_LE(summary.record.back().gradient_norm, 0.05);
  EXPECT_GT(summary.record.front().gradient_norm, 0.05);
}

TEST_P(EveryAlgorithm, StopsAtTheTimeLimit) {
  RosenbrockResiduals f;
  Vector x = RosenbrockResiduals::Start();
  MinimizerOptions options = OptionsFor(GetParam());
  options.stopping.max_time_s = 1e-12;
  const TrainingSummary summary = Minimize(f, options, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kMaxTime) << summary.BriefReport();
  EXPECT_EQ(summary.epochs, 0);
}

// A function that fails (returns false) everywhere, or after a number of evaluations.
class FailingRosenbrock : public RosenbrockResiduals {
 public:
  explicit FailingRosenbrock(int good_evaluations) : good_(good_evaluations) {}
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    RosenbrockResiduals::Evaluate(x, cost, gradient);
    return num_evaluations <= good_;
  }
  bool EvaluateNormalEquations(const Eigen::Ref<const Vector>& x, double* sum_squared,
                               Vector* jt_r, Matrix* jt_j) override {
    RosenbrockResiduals::EvaluateNormalEquations(x, sum_squared, jt_r, jt_j);
    return num_evaluations <= good_;
  }

 private:
  int good_;
};

TEST_P(EveryAlgorithm, ReportsANonFiniteStartAndLeavesXAlone) {
  FailingRosenbrock f(0);
  Vector x = RosenbrockResiduals::Start();
  const TrainingSummary summary = Minimize(f, OptionsFor(GetParam()), &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kNonFiniteCost) << summary.BriefReport();
  EXPECT_FALSE(summary.usable());
  EXPECT_EQ(x, RosenbrockResiduals::Start());
}

TEST_P(EveryAlgorithm, StopsWhenTheCostTurnsNonFiniteAndKeepsTheLastGoodIterate) {
  FailingRosenbrock f(12);
  Vector x = RosenbrockResiduals::Start();
  std::vector<Vector> recorded;
  TrainingHooks hooks;
  hooks.test_cost = [&](const Eigen::Ref<const Vector>& at) {
    recorded.emplace_back(at);
    return 0.0;
  };
  const TrainingSummary summary = Minimize(f, OptionsFor(GetParam()), &x, hooks);
  EXPECT_EQ(summary.stop_reason, StopReason::kNonFiniteCost) << summary.BriefReport();
  ASSERT_FALSE(recorded.empty());
  EXPECT_EQ(x, recorded.back());
  EXPECT_TRUE(std::isfinite(summary.final_cost));
  EXPECT_EQ(summary.record.size(), recorded.size());
}

INSTANTIATE_TEST_SUITE_P(Minimize, EveryAlgorithm, ::testing::ValuesIn(kAllAlgorithms), Name);

}  // namespace
}  // namespace propsense::train
