#include "propsense/train/trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <system_error>
#include <thread>

#include <nlohmann/json.hpp>

#include "propsense/train/error.h"

namespace propsense::train {
namespace {

// y = sin(x1) + x2^2 on n seeded uniform points, x1 in [-2, 2], x2 in [-1.5, 1.5].
Table SinPlusSquare(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix v(n, 3);
  for (int i = 0; i < n; ++i) {
    v(i, 0) = 2.0 * u(rng);
    v(i, 1) = 1.5 * u(rng);
    v(i, 2) = std::sin(v(i, 0)) + v(i, 1) * v(i, 1);
  }
  return Table({"x1_m", "x2_m", "y_n"}, v);
}

TrainOptions Options(Algorithm algorithm) {
  TrainOptions o;
  o.inputs = ParseInputList("x1_m,x2_m");
  o.outputs = {"y_n"};
  o.minimizer.algorithm = algorithm;
  o.seed = 11;
  return o;
}

double TestMse(const TrainReport& r) {
  for (const SplitMetrics& m : r.metrics) {
    if (m.split == Split::kTest) return m.outputs.at(0).mse;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(TrainNetwork, LevenbergMarquardtFitsSinPlusSquareBelowTestMse1e3) {
  const TrainReport r = TrainNetwork(SinPlusSquare(400, 5), Options(Algorithm::kLevenbergMarquardt));
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.num_train, 280);
  EXPECT_EQ(r.num_validation, 60);
  EXPECT_EQ(r.num_test, 60);
  // Test MSE in the output's own units; the output variance is about 0.9.
  EXPECT_LT(TestMse(r), 1e-3) << r.summary.BriefReport();
  EXPECT_EQ(r.model.training.algorithm, "trainlm");
  EXPECT_EQ(r.model.network.hidden_sizes, std::vector<int>({10}));
  EXPECT_FALSE(r.summary.record.empty());
}

TEST(TrainNetwork, ScaledConjugateGradientFitsSinPlusSquareBelowTestMse1e2) {
  // MATLAB defaults (max_fail 6, 1000 epochs); noise-free data; the claim is the typical run:
  // the median of seven seeds' test MSE. From the 1990 paper's Nguyen-Widrow weights (row norm
  // 0.7 S^(1/R)); from MATLAB initnw's twice larger ones, the default, the same seeds' median is
  // 2.6e-2: more hidden units start saturated and max_fail stops SCG earlier.
  std::vector<double> test_mse;
  for (std::uint64_t seed = 11; seed < 18; ++seed) {
    TrainOptions o = Options(Algorithm::kScaledConjugateGradient);
    o.initialization = Initialization::kNguyenWidrow;
    o.seed = seed;
    const TrainReport r = TrainNetwork(SinPlusSquare(400, 5), o);
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_EQ(r.model.training.algorithm, "trainscg");
    test_mse.push_back(TestMse(r));
  }
  std::sort(test_mse.begin(), test_mse.end());
  EXPECT_LT(test_mse[3], 1e-2) << "seven seeds, sorted: " << ::testing::PrintToString(test_mse);
}

TEST(TrainNetwork, IncrementalBackPropagationIsAvailableThroughTheFacade) {
  TrainOptions o = Options(Algorithm::kScaledConjugateGradient);
  o.incremental = true;
  // The 1990 paper's Nguyen-Widrow weights (row norm 0.7 S^(1/R)): on-line BP at this small
  // learning rate needs more than 200 epochs from initnw's twice larger ones.
  o.initialization = Initialization::kNguyenWidrow;
  o.incremental_options.learning_rate = 0.02;
  o.incremental_options.momentum = 0.5;
  o.minimizer.stopping.max_epochs = 200;
  const TrainReport r = TrainNetwork(SinPlusSquare(300, 5), o);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.model.training.algorithm, "incremental");
  EXPECT_LT(TestMse(r), 0.05) << r.summary.BriefReport();
}

TEST(TrainNetwork, NoHiddenLayerGivesTheLeastSquaresLinearModel) {
  // y = 2 a - 3 b + 1 exactly: a linear net must reproduce it.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  Matrix v(100, 3);
  for (int i = 0; i < 100; ++i) {
    v(i, 0) = u(rng);
    v(i, 1) = u(rng);
    v(i, 2) = 2 * v(i, 0) - 3 * v(i, 1) + 1;
  }
  TrainOptions o;
  o.inputs = ParseInputList("a_m,b_m");
  o.outputs = {"y_n"};
  o.hidden_sizes = {};
  const TrainReport r = TrainNetwork(Table({"a_m", "b_m", "y_n"}, v), o);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_LT(r.metrics.back().outputs[0].max_error, 1e-6);
  const Table probe({"a_m", "b_m"}, (Matrix(1, 2) << 4.0, 1.0).finished());
  EXPECT_NEAR(Predict(r.model, probe).values(0, 0), 6.0, 1e-6);
}

TEST(TrainNetwork, MultiStartIsDeterministicAndKeepsTheBestValidationRestart) {
  TrainOptions o = Options(Algorithm::kScaledConjugateGradient);
  o.hidden_sizes = {4};
  o.minimizer.stopping.max_epochs = 60;
  o.restarts = 4;
  o.threads = 2;
  const Table t = SinPlusSquare(200, 9);
  const TrainReport a = TrainNetwork(t, o);
  o.threads = 1;
  const TrainReport b = TrainNetwork(t, o);
  ASSERT_TRUE(a.success && b.success);
  EXPECT_EQ(a.model.weights, b.model.weights);
  ASSERT_EQ(a.restarts.size(), 4u);
  double best = std::numeric_limits<double>::infinity();
  int best_k = -1;
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(a.restarts[static_cast<std::size_t>(k)].seed, 11u + static_cast<unsigned>(k));
    EXPECT_EQ(a.restarts[static_cast<std::size_t>(k)].validation_perf,
              b.restarts[static_cast<std::size_t>(k)].validation_perf);
    if (a.restarts[static_cast<std::size_t>(k)].validation_perf < best) {
      best = a.restarts[static_cast<std::size_t>(k)].validation_perf;
      best_k = k;
    }
    sum += a.restarts[static_cast<std::size_t>(k)].test_perf;
  }
  EXPECT_EQ(a.best_restart, best_k);
  EXPECT_EQ(a.model.training.validation_perf, best);
  EXPECT_NEAR(a.test_perf_mean, sum / 4, 1e-15);
  EXPECT_GT(a.test_perf_sd, 0.0);
  // The restarts differ (different initial weights).
  EXPECT_NE(a.restarts[0].validation_perf, a.restarts[1].validation_perf);
}

TEST(TrainNetwork, DivergenceIsReportedAndGivesNoModel) {
  TrainOptions o = Options(Algorithm::kScaledConjugateGradient);
  o.hidden_sizes = {};
  o.incremental = true;
  o.incremental_options.learning_rate = 1e4;
  const TrainReport r = TrainNetwork(SinPlusSquare(100, 1), o);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("non_finite_cost"), std::string::npos) << r.message;
  // No model: no weights, no architecture, no metrics to report.
  EXPECT_EQ(r.model.weights.size(), 0);
  EXPECT_TRUE(r.model.inputs.empty());
  EXPECT_TRUE(r.metrics.empty());
}

TEST(TrainNetwork, BadInputIsAnInputError) {
  TrainOptions o = Options(Algorithm::kLevenbergMarquardt);
  o.inputs = ParseInputList("x1_m,rpm");
  EXPECT_THROW(TrainNetwork(SinPlusSquare(50, 1), o), InputError);
  o = Options(Algorithm::kLevenbergMarquardt);
  o.restarts = 0;
  try {
    TrainNetwork(SinPlusSquare(50, 1), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "train.restarts must be in [1, 100000], got 0");
  }
}

TEST(TrainNetwork, ConstantInputsAreReportedAndDropped) {
  Table t = SinPlusSquare(120, 2);
  t.AddColumn("draft_m", Eigen::VectorXd::Constant(120, 5.5));
  TrainOptions o = Options(Algorithm::kLevenbergMarquardt);
  o.inputs = ParseInputList("x1_m,draft_m,x2_m");
  o.minimizer.stopping.max_epochs = 5;
  const TrainReport r = TrainNetwork(t, o);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.removed_inputs, std::vector<std::string>({"draft_m"}));
  EXPECT_EQ(r.model.network.num_inputs, 2);
  // The model still takes all three columns.
  EXPECT_TRUE(std::isfinite(Predict(r.model, t).values(0, 0)));
}

TEST(TrainOptions, DefaultsAreFitnetsAndTheLegacyPresetIsNnt4) {
  const TrainOptions o;
  EXPECT_EQ(o.hidden_sizes, std::vector<int>({10}));
  EXPECT_EQ(o.hidden_activation, Activation::kTanh);
  EXPECT_EQ(o.output_activation, Activation::kLinear);
  EXPECT_EQ(o.minimizer.algorithm, Algorithm::kLevenbergMarquardt);
  EXPECT_EQ(o.input_scaling.method, ScalingMethod::kMapMinMax);
  EXPECT_EQ(o.division.method, DivisionMethod::kRandom);
  EXPECT_DOUBLE_EQ(o.division.train, 0.70);
  EXPECT_EQ(o.minimizer.stopping.max_fail.value_or(6), 6);
  const TrainOptions legacy = TrainOptions::MatlabLegacy2002();
  EXPECT_EQ(legacy.minimizer.stopping.max_epochs, 100);
  EXPECT_EQ(legacy.minimizer.stopping.min_gradient, 1e-6);
  EXPECT_EQ(legacy.minimizer.stopping.max_fail, 6);  // NNT 4 "numFail > 5"
  EXPECT_EQ(legacy.minimizer.algorithm, Algorithm::kConjugateGradientFletcherReeves);
  // Outside the CG family the 2002 preset keeps today's defaults.
  const TrainOptions legacy_lm = TrainOptions::MatlabLegacy2002(Algorithm::kLevenbergMarquardt);
  EXPECT_EQ(legacy_lm.minimizer.stopping.max_epochs, 1000);
  EXPECT_FALSE(legacy_lm.minimizer.stopping.max_fail.has_value());
  // The preset reaches the trainers' release forms, not only the stopping rule, and keeps the
  // line search's other parameters.
  EXPECT_EQ(legacy.minimizer.line_search_options.matlab_release,
            LineSearchOptions::MatlabRelease::kNnt4);
  EXPECT_EQ(legacy_lm.minimizer.levenberg_marquardt.release, LevenbergMarquardtRelease::kLegacy);
  TrainOptions tuned;
  tuned.minimizer.algorithm = Algorithm::kConjugateGradientPolakRibiere;
  tuned.minimizer.line_search_options.delta = 0.05;
  tuned.ApplyMatlabLegacy2002();
  EXPECT_EQ(tuned.minimizer.line_search_options.delta, 0.05);
  EXPECT_EQ(tuned.minimizer.line_search_options.matlab_release,
            LineSearchOptions::MatlabRelease::kNnt4);
  const TrainOptions m2008 = TrainOptions::Matlab2008();
  EXPECT_EQ(m2008.minimizer.algorithm, Algorithm::kLevenbergMarquardt);
  EXPECT_EQ(m2008.minimizer.levenberg_marquardt.release, LevenbergMarquardtRelease::kLegacy);
  EXPECT_EQ(m2008.minimizer.line_search_options.matlab_release,
            LineSearchOptions::MatlabRelease::kR2012b);
  EXPECT_EQ(m2008.minimizer.stopping.max_epochs, 1000);
  // Every MATLAB preset initialises with MATLAB's initnw.
  EXPECT_EQ(o.initialization, Initialization::kNguyenWidrowMatlab);
  EXPECT_EQ(legacy.initialization, Initialization::kNguyenWidrowMatlab);
  EXPECT_EQ(m2008.initialization, Initialization::kNguyenWidrowMatlab);
  EXPECT_EQ(ParseHiddenSizes("10,5"), std::vector<int>({10, 5}));
  EXPECT_TRUE(ParseHiddenSizes("0").empty());
  EXPECT_THROW(ParseHiddenSizes("10,0"), InputError);
}

TEST(TrainReportToJson, HoldsTheSummaryKeys) {
  TrainOptions o = Options(Algorithm::kScaledConjugateGradient);
  o.minimizer.stopping.max_epochs = 3;
  const TrainReport r = TrainNetwork(SinPlusSquare(60, 1), o);
  const nlohmann::json j = nlohmann::json::parse(TrainReportToJson(r));
  for (const char* key : {"stop_reason", "epochs", "training_time_s", "best_epoch", "train_perf",
                          "validation_perf", "test_perf", "restarts", "metrics"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["epochs"].get<int>(), r.summary.epochs);
  const Table record = TrainingRecordTable(r.summary.record);
  EXPECT_EQ(record.num_rows(), static_cast<Eigen::Index>(r.summary.record.size()));
  EXPECT_TRUE(record.HasColumn("validation_failures"));
  EXPECT_TRUE(record.HasColumn("gradient_norm"));
}

}  // namespace
}  // namespace propsense::train

namespace propsense::train {
namespace {

// Issue 12: restart threads that cannot be started (PID or memory limit) do not abort the
// process; the restarts run on the threads that started and give the same model.
TEST(TrainNetwork, FailedThreadStartsFallBackToFewerThreadsWithTheSameResult) {
  TrainOptions o = Options(Algorithm::kScaledConjugateGradient);
  o.hidden_sizes = {3};
  o.minimizer.stopping.max_epochs = 30;
  o.restarts = 6;
  o.threads = 1;
  const Table t = SinPlusSquare(120, 5);
  const TrainReport serial = TrainNetwork(t, o);
  o.threads = 6;
  int starts = 0;
  o.start_thread = [&starts](std::function<void()> body) {
    if (starts++ >= 1) throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
    return std::thread(std::move(body));
  };
  const TrainReport fallback = TrainNetwork(t, o);
  ASSERT_TRUE(serial.success && fallback.success);
  EXPECT_TRUE(fallback.thread_start_failed);
  EXPECT_EQ(fallback.threads_used, 2);
  EXPECT_FALSE(serial.thread_start_failed);
  EXPECT_EQ(fallback.model.weights, serial.model.weights);
  EXPECT_EQ(fallback.best_restart, serial.best_restart);
}

TEST(TrainOptions, RestartsAndThreadsHaveUpperLimits) {
  TrainOptions o;
  o.hidden_sizes = {2};
  std::string error;
  o.restarts = TrainOptions::kMaxRestarts + 1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "train.restarts must be in [1, 100000], got 100001");
  o.restarts = 1;
  o.threads = TrainOptions::kMaxThreads + 1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "train.threads must be in [0, 1024], got 1025");
}

// Threads inside one training: LM on 12000 rows (8400 for training) puts at least two chunks of normal equations on
// threads (started through start_thread, counted); the same count gives the same bits, and
// 1 vs 2 threads differ only by the reduction's rounding over a few epochs.
TEST(TrainNetwork, TrainingThreadsSplitOneTrainingWithTheSameBitsPerCount) {
  TrainOptions o = Options(Algorithm::kLevenbergMarquardt);
  o.minimizer.stopping.max_epochs = 5;
  const Table t = SinPlusSquare(12000, 7);
  const TrainReport one = TrainNetwork(t, o);
  o.training_threads = 2;
  int starts = 0;
  o.start_thread = [&starts](std::function<void()> body) {
    ++starts;
    return std::thread(std::move(body));
  };
  const TrainReport two = TrainNetwork(t, o);
  const int starts_first = starts;
  const TrainReport two_again = TrainNetwork(t, o);
  ASSERT_TRUE(one.success && two.success && two_again.success) << two.message;
  EXPECT_GT(starts_first, 0);
  EXPECT_EQ(two.model.weights, two_again.model.weights);
  EXPECT_LT((one.model.weights - two.model.weights).norm(), 1e-8 * one.model.weights.norm());
  EXPECT_NE(TrainingFingerprint(o, "h"), TrainingFingerprint(Options(Algorithm::kLevenbergMarquardt), "h"));
  o.training_threads = TrainOptions::kMaxThreads + 1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "train.training_threads must be in [0, 1024], got 1025");
}

}  // namespace
}  // namespace propsense::train

namespace propsense::train {
namespace {

TrainReport TrainedForInit() {
  TrainOptions o = Options(Algorithm::kScaledConjugateGradient);
  o.hidden_sizes = {6};
  o.minimizer.stopping.max_epochs = 30;
  return TrainNetwork(SinPlusSquare(120, 2), o);
}

TEST(TrainNetworkInit, ZeroEpochsFromAModelReturnItsWeightsAndScalers) {
  const TrainReport a = TrainedForInit();
  ASSERT_TRUE(a.success);
  TrainOptions o = Options(Algorithm::kLevenbergMarquardt);
  o.hidden_sizes = {6};
  o.initial_model = a.model;
  o.minimizer.stopping.max_epochs = 0;
  // Other data: the model's scalers are used unless refit_scalers.
  const TrainReport b = TrainNetwork(SinPlusSquare(80, 9), o);
  ASSERT_TRUE(b.success) << b.message;
  EXPECT_EQ(b.summary.epochs, 0);
  EXPECT_EQ(b.model.weights, a.model.weights);
  EXPECT_EQ(b.model.input_scaler.x_min, a.model.input_scaler.x_min);
  EXPECT_EQ(b.model.output_scaler.x_max, a.model.output_scaler.x_max);
  // Refitting the scalers on the other data changes them, the weights still start as given.
  o.refit_scalers = true;
  const TrainReport c = TrainNetwork(SinPlusSquare(80, 9), o);
  ASSERT_TRUE(c.success);
  EXPECT_EQ(c.model.weights, a.model.weights);
  EXPECT_NE(c.model.input_scaler.x_min, a.model.input_scaler.x_min);
  // Training on from the model lowers the training error it had on its own data.
  o.refit_scalers = false;
  o.minimizer.stopping.max_epochs = 20;
  o.minimizer.stopping.max_fail = 0;
  const TrainReport d = TrainNetwork(SinPlusSquare(120, 2), o);
  ASSERT_TRUE(d.success);
  EXPECT_DOUBLE_EQ(d.summary.record.front().cost, a.restarts[0].train_perf);
  EXPECT_LT(d.best().train_perf, a.best().train_perf);
}

std::string InitError(const TrainOptions& o) {
  try {
    TrainNetwork(SinPlusSquare(120, 2), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TrainNetworkInit, AnArchitectureMismatchNamesTheField) {
  const TrainReport a = TrainedForInit();
  ASSERT_TRUE(a.success);
  TrainOptions o = Options(Algorithm::kScaledConjugateGradient);
  o.hidden_sizes = {6};
  o.initial_model = a.model;
  TrainOptions bad = o;
  bad.hidden_sizes = {5};
  EXPECT_NE(InitError(bad).find("hidden sizes differs: the model has 6, this run has 5"),
            std::string::npos) << InitError(bad);
  bad = o;
  bad.hidden_activation = Activation::kLogistic;
  EXPECT_NE(InitError(bad).find("hidden activation of layer 1"), std::string::npos) << InitError(bad);
  bad = o;
  bad.output_activation = Activation::kTanh;
  EXPECT_NE(InitError(bad).find("output activation"), std::string::npos);
  bad = o;
  bad.inputs = ParseInputList("x2_m,x1_m");
  EXPECT_NE(InitError(bad).find("inputs differs"), std::string::npos) << InitError(bad);
  bad = o;
  bad.inputs = ParseInputList("x1_m@0,1,x2_m");
  EXPECT_NE(InitError(bad).find("inputs differs"), std::string::npos) << InitError(bad);
  bad = o;
  bad.input_scaling.method = ScalingMethod::kMapStd;
  EXPECT_NE(InitError(bad).find("input scaling"), std::string::npos) << InitError(bad);
  bad = o;
  bad.hidden_sizes = {6, 2};
  EXPECT_NE(InitError(bad).find("hidden sizes"), std::string::npos);
  // Restarts would all start from the same weights: refused.
  bad = o;
  bad.restarts = 3;
  EXPECT_NE(InitError(bad).find("restarts must be 1 with an initial model"), std::string::npos);
}

}  // namespace
}  // namespace propsense::train

namespace propsense::train {
namespace {

// Early stopping through TrainNetwork on a real validation split: a 20-hidden net on 40 noisy
// training rows overfits, MATLAB's max_fail rule stops it, and the model returned is the best
// validation epoch's. Independent check: with scaling off the record's validation cost is the
// plain MSE, so the model's own predictions on the validation rows (block division: the second
// half of the file) must reproduce the record's minimum, not the last epoch's value.
TEST(TrainNetwork, EarlyStoppingReturnsTheBestValidationEpochsWeights) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.3);
  const int n = 80;
  Matrix v(n, 2);
  for (int i = 0; i < n; ++i) {
    v(i, 0) = u(rng);
    v(i, 1) = std::sin(3.0 * v(i, 0)) + noise(rng);
  }
  const Table table({"x_m", "y_n"}, v);
  TrainOptions o;
  o.inputs = ParseInputList("x_m");
  o.outputs = {"y_n"};
  o.hidden_sizes = {20};
  o.division.method = DivisionMethod::kBlock;
  o.division.train = 0.5;
  o.division.validation = 0.5;
  o.division.test = 0.0;
  o.input_scaling.method = ScalingMethod::kNone;
  o.output_scaling.method = ScalingMethod::kNone;
  o.minimizer.algorithm = Algorithm::kScaledConjugateGradient;
  o.minimizer.stopping.max_epochs = 5000;
  o.minimizer.stopping.max_fail = 6;
  o.seed = 5;
  const TrainReport r = TrainNetwork(table, o);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.num_train, 40);
  ASSERT_EQ(r.num_validation, 40);
  const TrainingSummary& s = r.summary;
  ASSERT_EQ(s.stop_reason, StopReason::kMaxFail) << s.BriefReport();
  ASSERT_LT(s.best_epoch, s.epochs);
  EXPECT_EQ(s.epochs - s.best_epoch, 6);  // six failures in a row after the best epoch
  double best = std::numeric_limits<double>::infinity();
  int best_at = -1;
  for (const EpochRecord& e : s.record) {
    if (e.validation_cost < best) {
      best = e.validation_cost;
      best_at = e.epoch;
    }
  }
  EXPECT_EQ(best_at, s.best_epoch);
  const double last = s.record.back().validation_cost;
  ASSERT_GT(last, best);
  const Table validation_rows({"x_m", "y_n"}, v.bottomRows(40).eval());
  const Prediction p = Predict(r.model, validation_rows);
  const double mse = (p.values.row(0).transpose() - v.col(1).tail(40)).squaredNorm() / 40.0;
  EXPECT_NEAR(mse, best, 1e-12 * best);
}

}  // namespace
}  // namespace propsense::train
