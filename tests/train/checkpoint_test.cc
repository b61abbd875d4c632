// Checkpoint files and resume: exact doubles, hostile files, and for every trainer a run
// interrupted twice and resumed through the file ends bit for bit where the uninterrupted run
// ends.
#include "propsense/train/checkpoint.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "propsense/train/atomic_file.h"
#include "propsense/train/error.h"
#include "propsense/train/trainer.h"
#include "test_functions.h"

namespace propsense::train {
namespace {

std::uint64_t Bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(ExactDouble, EveryBitPatternRoundTrips) {
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                0.1,
                                -2.5e-300,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::lowest(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::denorm_min(),
                                3.0 * std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::epsilon()};
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = rng();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  for (const double v : values) {
    double back = 1.0;
    ASSERT_TRUE(ParseExactDouble(FormatExactDouble(v), &back)) << FormatExactDouble(v);
    ASSERT_EQ(Bits(back), Bits(v)) << FormatExactDouble(v);
  }
  double v = 0.0;
  ASSERT_TRUE(ParseExactDouble(FormatExactDouble(std::nan("")), &v));
  EXPECT_TRUE(std::isnan(v));
  ASSERT_TRUE(ParseExactDouble("-inf", &v));
  EXPECT_EQ(v, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(FormatExactDouble(1.0), "0x1p+0");
  for (const char* bad : {"", "1.0 ", " 1", "0x1p+0x", "nan(1)", "infinity", "1e400", "abc", "--1"}) {
    EXPECT_FALSE(ParseExactDouble(bad, &v)) << bad;
  }
}

// y = sin(x1) + x2^2 / 2 on seeded points, division 60/20/20 at random.
Table Data(int n) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix v(n, 3);
  for (int i = 0; i < n; ++i) {
    v(i, 0) = 2.0 * u(rng);
    v(i, 1) = 1.5 * u(rng);
    v(i, 2) = std::sin(v(i, 0)) + 0.5 * v(i, 1) * v(i, 1) + 0.05 * u(rng);
  }
  return Table({"x1_m", "x2_m", "y_n"}, v);
}

TrainOptions Options(const std::string& algorithm) {
  TrainOptions o;
  o.inputs = ParseInputList("x1_m,x2_m");
  o.outputs = {"y_n"};
  o.hidden_sizes = {4};
  o.division = ParseDivision("random:0.6,0.2,0.2");
  o.seed = 5;
  o.threads = 1;
  o.data_hash = std::string(16, '0');
  if (algorithm == "incremental") {
    o.incremental = true;
    o.incremental_options.learning_rate = 0.05;
    o.incremental_options.momentum = 0.5;  // the previous change is part of the state
  } else {
    o.minimizer.algorithm = *AlgorithmFromString(algorithm);
  }
  if (algorithm == "gdm" || algorithm == "gdx" || algorithm == "gd" || algorithm == "gda") {
    o.minimizer.gradient_descent.learning_rate = 0.5;
  }
  if (algorithm == "rprop") {
    o.minimizer.rprop = RpropOptions::Proben1Mlp();  // random initial steps: stored, not redrawn
  }
  o.minimizer.stopping.max_epochs = 30;
  o.minimizer.stopping.max_fail = 25;  // validation failures are counted and carried
  o.minimizer.stopping.min_gradient = 0.0;
  return o;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("propsense_checkpoint_" + name + "_" + std::to_string(::getpid()) + ".json"))
      .string();
}

// Trains with a checkpoint file and an interrupt raised at `stop_epoch` of `stop_restart`.
TrainReport TrainInterrupted(const Table& table, TrainOptions o, const std::string& path,
                             int stop_epoch, std::optional<TrainingCheckpoint> resume,
                             int stop_restart = 0) {
  std::atomic<bool> interrupt{false};
  o.checkpoint_path = path;
  o.checkpoint_every = 4;
  o.interrupt = &interrupt;
  o.resume = std::move(resume);
  o.resume_source = path;
  o.on_epoch = [&interrupt, stop_epoch, stop_restart](int restart, const EpochRecord& r) {
    if (restart == stop_restart && r.epoch == stop_epoch) interrupt = true;
    return true;
  };
  return TrainNetwork(table, o);
}

void ExpectSameRun(const TrainReport& a, const TrainReport& b) {
  ASSERT_TRUE(a.success);
  ASSERT_TRUE(b.success);
  EXPECT_FALSE(b.interrupted);
  EXPECT_EQ(a.summary.stop_reason, b.summary.stop_reason);
  EXPECT_EQ(a.summary.epochs, b.summary.epochs);
  EXPECT_EQ(a.summary.best_epoch, b.summary.best_epoch);
  EXPECT_EQ(a.best_restart, b.best_restart);
  ASSERT_EQ(a.model.weights.size(), b.model.weights.size());
  for (Eigen::Index i = 0; i < a.model.weights.size(); ++i) {
    ASSERT_EQ(Bits(a.model.weights[i]), Bits(b.model.weights[i])) << "weight " << i;
  }
  ASSERT_EQ(a.summary.record.size(), b.summary.record.size());
  for (std::size_t e = 0; e < a.summary.record.size(); ++e) {
    ASSERT_EQ(Bits(a.summary.record[e].cost), Bits(b.summary.record[e].cost)) << "epoch " << e;
    ASSERT_EQ(a.summary.record[e].validation_failures, b.summary.record[e].validation_failures);
  }
  EXPECT_EQ(a.summary.num_cost_evaluations, b.summary.num_cost_evaluations);
}

class ResumeEveryTrainer : public ::testing::TestWithParam<std::string> {};

TEST_P(ResumeEveryTrainer, TwoInterruptsAndResumesThroughTheFileGiveTheUninterruptedRun) {
  const Table table = Data(60);
  const TrainOptions o = Options(GetParam());
  const TrainReport full = TrainNetwork(table, o);
  ASSERT_TRUE(full.success) << full.message;
  ASSERT_GT(full.summary.epochs, 12) << "the run must last past both interrupts";
  const std::string path = TempPath(GetParam());
  const TrainReport first = TrainInterrupted(table, o, path, 5, std::nullopt);
  ASSERT_TRUE(first.interrupted);
  EXPECT_EQ(first.summary.stop_reason, StopReason::kInterrupted);
  EXPECT_EQ(first.summary.epochs, 5);
  const TrainReport second = TrainInterrupted(table, o, path, 11, LoadCheckpoint(path));
  ASSERT_TRUE(second.interrupted);
  EXPECT_EQ(second.summary.epochs, 11);
  const TrainReport last = TrainInterrupted(table, o, path, -1, LoadCheckpoint(path));
  ExpectSameRun(full, last);
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(Trainers, ResumeEveryTrainer,
                         ::testing::Values("gd", "gdm", "gda", "gdx", "rprop", "cgf", "cgp",
                                           "cgb", "scg", "oss", "lm", "br", "bfgs", "incremental"),
                         [](const auto& param_info) { return param_info.param; });

TEST(Resume, PowellBealeAndOtherLineSearchesResumeExactly) {
  const Table table = Data(60);
  for (const LineSearchType search :
       {LineSearchType::kBacktracking, LineSearchType::kGoldenSection, LineSearchType::kBrent}) {
    TrainOptions o = Options("cgb");
    o.minimizer.line_search = search;
    const TrainReport full = TrainNetwork(table, o);
    ASSERT_GT(full.summary.epochs, 8);
    const std::string path = TempPath("cgb_search");
    ASSERT_TRUE(TrainInterrupted(table, o, path, 7, std::nullopt).interrupted);
    ExpectSameRun(full, TrainInterrupted(table, o, path, -1, LoadCheckpoint(path)));
    std::remove(path.c_str());
  }
}

TEST(Resume, PrecheltStoppingStateResumesExactly) {
  const Table table = Data(60);
  TrainOptions o = Options("rprop");
  o.minimizer.stopping.validation_rule = ValidationRule::kUpStrips;
  o.minimizer.stopping.rule_strips = 3;
  o.minimizer.stopping.strip_length = 2;
  o.minimizer.stopping.min_training_progress = 0.5;
  o.minimizer.stopping.max_epochs = 200;
  const TrainReport full = TrainNetwork(table, o);
  ASSERT_GT(full.summary.epochs, 9);
  const std::string path = TempPath("prechelt");
  ASSERT_TRUE(TrainInterrupted(table, o, path, 9, std::nullopt).interrupted);
  ExpectSameRun(full, TrainInterrupted(table, o, path, -1, LoadCheckpoint(path)));
  std::remove(path.c_str());
}

TEST(Resume, MultiStartRunsCheckpointEveryStartAndResumeToTheSameBest) {
  const Table table = Data(60);
  TrainOptions o = Options("scg");
  o.restarts = 4;
  o.threads = 2;
  const TrainReport full = TrainNetwork(table, o);
  const std::string path = TempPath("multistart");
  // Interrupted in restart 1: the restart running beside it stops too, later ones stay pending.
  const TrainReport first = TrainInterrupted(table, o, path, 6, std::nullopt, 1);
  ASSERT_TRUE(first.interrupted);
  const TrainingCheckpoint saved = LoadCheckpoint(path);
  ASSERT_EQ(saved.restarts.size(), 4u);
  int running = 0, pending = 0;
  for (const RestartCheckpoint& r : saved.restarts) {
    running += r.status == RestartStatus::kRunning;
    pending += r.status == RestartStatus::kPending;
  }
  EXPECT_GE(running, 1);
  EXPECT_EQ(pending, first.restarts_pending);
  const TrainReport last = TrainInterrupted(table, o, path, -1, saved);
  ExpectSameRun(full, last);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(full.restarts[static_cast<std::size_t>(k)].epochs,
              last.restarts[static_cast<std::size_t>(k)].epochs);
    EXPECT_EQ(Bits(full.restarts[static_cast<std::size_t>(k)].test_perf),
              Bits(last.restarts[static_cast<std::size_t>(k)].test_perf));
  }
  EXPECT_EQ(Bits(full.test_perf_mean), Bits(last.test_perf_mean));
  std::remove(path.c_str());
}

TEST(Resume, LbfgsRestartsItsMemoryFromTheCheckpointAndStillConverges) {
  // NLopt's L-BFGS memory cannot be restored: the resumed run restarts it from the
  // checkpointed weights. It is not the uninterrupted trajectory, but it converges as well.
  const Table table = Data(60);
  TrainOptions o = Options("lbfgs");
  o.minimizer.stopping.max_epochs = 300;
  o.minimizer.stopping.max_fail = 0;
  o.division = ParseDivision("all");
  const TrainReport full = TrainNetwork(table, o);
  const std::string path = TempPath("lbfgs");
  const TrainReport first = TrainInterrupted(table, o, path, 10, std::nullopt);
  ASSERT_TRUE(first.interrupted);
  const TrainReport last = TrainInterrupted(table, o, path, -1, LoadCheckpoint(path));
  ASSERT_TRUE(last.success);
  EXPECT_FALSE(last.interrupted);
  // The record continues: epochs 0..10 are the interrupted run's, bit for bit.
  ASSERT_GT(last.summary.record.size(), 11u);
  for (std::size_t e = 0; e <= 10; ++e) {
    EXPECT_EQ(Bits(full.summary.record[e].cost), Bits(last.summary.record[e].cost));
  }
  // Measured: 300 epochs end at cost 1.0e-3 uninterrupted and 2.2e-3 resumed (start 0.6).
  const double start = full.summary.record.front().cost;
  EXPECT_LT(full.summary.record.back().cost, 0.01 * start);
  EXPECT_LT(last.summary.record.back().cost, 0.01 * start);
  std::remove(path.c_str());
}

TEST(Resume, LbfgsResumedOnRosenbrockStillReachesTheMinimum) {
  // Independent truth: the minimum of Rosenbrock's function is (1, 1).
  testing::Rosenbrock f;
  MinimizerOptions options;
  options.algorithm = Algorithm::kLbfgs;
  options.stopping.max_epochs = 500;
  options.stopping.min_gradient = 1e-9;
  std::atomic<bool> interrupt{false};
  TrainerState saved;
  TrainingHooks hooks;
  hooks.interrupt = &interrupt;
  hooks.on_checkpoint = [&saved](const TrainerState& s) { saved = s; };
  hooks.on_epoch = [&interrupt](const EpochRecord& r) {
    if (r.epoch == 8) interrupt = true;
    return true;
  };
  Vector x(2);
  x << -1.2, 1.0;
  const TrainingSummary first = Minimize(f, options, &x, hooks);
  ASSERT_EQ(first.stop_reason, StopReason::kInterrupted);
  ASSERT_EQ(saved.epoch, 8);
  TrainingHooks resume;
  resume.resume = &saved;
  Vector y(2);
  const TrainingSummary last = Minimize(f, options, &y, resume);
  // NLopt ends by itself at the minimum (kMinStep) or the gradient test fires first.
  EXPECT_TRUE(last.stop_reason == StopReason::kMinGradient ||
              last.stop_reason == StopReason::kMinStep)
      << last.BriefReport();
  EXPECT_GT(last.epochs, 8);
  EXPECT_NEAR(y[0], 1.0, 1e-6);
  EXPECT_NEAR(y[1], 1.0, 1e-6);
}

TEST(Resume, DifferentOptionsAreRefusedByName) {
  const Table table = Data(60);
  const TrainOptions o = Options("scg");
  const std::string path = TempPath("options");
  ASSERT_TRUE(TrainInterrupted(table, o, path, 3, std::nullopt).interrupted);
  TrainOptions other = Options("scg");
  other.minimizer.scg.sigma = 1e-5;
  try {
    TrainInterrupted(table, other, path, -1, LoadCheckpoint(path));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scg = "), std::string::npos) << e.what();
  }
  other = Options("lm");
  try {
    TrainInterrupted(table, other, path, -1, LoadCheckpoint(path));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("algorithm = trainscg"), std::string::npos) << e.what();
  }
  other = Options("scg");
  other.data_hash = std::string(16, '1');
  EXPECT_THROW(TrainInterrupted(table, other, path, -1, LoadCheckpoint(path)), InputError);
  std::remove(path.c_str());
}

std::string ExpectLoadError(const std::string& text, const std::string& path_text) {
  try {
    CheckpointFromJson(text, "ck.json");
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path_text), std::string::npos) << what;
    EXPECT_EQ(what.rfind("ck.json", 0), 0u) << what;
    return what;
  }
  ADD_FAILURE() << "expected InputError for " << path_text;
  return {};
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(CheckpointFile, HostileContentIsRefusedNamingTheField) {
  const Table table = Data(60);
  const TrainOptions o = Options("rprop");
  const std::string path = TempPath("hostile");
  ASSERT_TRUE(TrainInterrupted(table, o, path, 4, std::nullopt).interrupted);
  const std::string good = ReadFileToString(path);
  std::remove(path.c_str());
  EXPECT_NO_THROW(CheckpointFromJson(good, "ck.json"));
  ExpectLoadError(good.substr(0, good.size() / 2), "ck.json:1:");
  ExpectLoadError(Replace(good, "\"format_version\":1", "\"format_version\":7"), "format_version");
  ExpectLoadError(Replace(good, "\"status\":\"running\"", "\"status\":\"maybe\""),
                  "restarts[0].status");
  ExpectLoadError(Replace(good, "\"epoch\":4", "\"epoch\":-4"), "restarts[0].state.epoch");
  ExpectLoadError(Replace(good, "\"epoch\":4", "\"epoch\":5"), "restarts[0].state.record");
  ExpectLoadError(Replace(good, "\"x\":[\"", "\"x\":[\"zz\",\""), "restarts[0].state.x[0]");
  ExpectLoadError(Replace(good, "\"delta\":[\"", "\"delta\":[\"inf\",\""),
                  "restarts[0].state.vectors.delta[0]");
  ExpectLoadError(Replace(good, "\"format\":\"propsense-training-checkpoint\"", "\"format\":\"x\""),
                  "format");
  // A state vector of the wrong size is found when the trainer resumes, by name.
  const std::string short_delta = Replace(good, "\"delta\":[\"", "\"delta\":[\"0x1p-4\",\"");
  try {
    TrainOptions resumed = o;
    resumed.resume = CheckpointFromJson(short_delta, "ck.json");
    TrainNetwork(table, resumed);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'delta'"), std::string::npos) << e.what();
  }
}

TEST(CheckpointFile, AlgorithmValuesOutOfRangeAreRefusedByName) {
  // An LM mu <= 0 would never pass mu_max in the mu loop: refused before training.
  const Table table = Data(60);
  const TrainOptions o = Options("lm");
  const std::string path = TempPath("hostile_lm");
  ASSERT_TRUE(TrainInterrupted(table, o, path, 4, std::nullopt).interrupted);
  const std::string good = ReadFileToString(path);
  std::remove(path.c_str());
  const std::size_t at = good.find("\"mu\":\"");
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = good.find('"', at + 6);
  const std::string bad = good.substr(0, at) + "\"mu\":\"-0x1p+0" + good.substr(end);
  TrainOptions resumed = o;
  resumed.resume = CheckpointFromJson(bad, "ck.json");
  try {
    TrainNetwork(table, resumed);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'mu' is -1, outside"), std::string::npos) << e.what();
  }
}

TEST(CheckpointFile, TextRoundTripIsExact) {
  TrainingCheckpoint c;
  c.fingerprint = {{"a", "1"}, {"b", "x;y"}};
  RestartCheckpoint running;
  running.status = RestartStatus::kRunning;
  running.state.algorithm = "trainscg";
  running.state.epoch = 1;
  running.state.x = Vector::LinSpaced(5, -1.0 / 3.0, 7.0 / 11.0);
  running.state.best_x = running.state.x * 0.1;
  running.state.record.resize(2);
  running.state.record[1].epoch = 1;
  running.state.record[1].cost = 0.1 + 0.2;
  running.state.scalars["lambda"] = 5e-7 / 3.0;
  running.state.matrices["h"] = Matrix::Random(3, 2);
  running.state.integers["order"] = {2, 0, 1};
  running.state.texts["rng"] = "1 2 3";
  c.restarts.push_back(running);
  RestartCheckpoint pending;
  c.restarts.push_back(pending);
  const TrainingCheckpoint back = CheckpointFromJson(CheckpointToJson(c), "c");
  ASSERT_EQ(back.restarts.size(), 2u);
  EXPECT_EQ(back.fingerprint, c.fingerprint);
  const TrainerState& s = back.restarts[0].state;
  EXPECT_EQ(s.x, running.state.x);
  EXPECT_EQ(s.best_x, running.state.best_x);
  EXPECT_EQ(s.matrices.at("h"), running.state.matrices.at("h"));
  EXPECT_EQ(Bits(s.Scalar("lambda")), Bits(5e-7 / 3.0));
  EXPECT_EQ(Bits(s.record[1].cost), Bits(0.1 + 0.2));
  EXPECT_TRUE(std::isnan(s.record[1].validation_cost));
  EXPECT_EQ(s.integers.at("order"), (std::vector<std::int64_t>{2, 0, 1}));
  EXPECT_EQ(s.Text("rng"), "1 2 3");
  EXPECT_EQ(back.restarts[1].status, RestartStatus::kPending);
}

}  // namespace
}  // namespace propsense::train
