#include "propsense/train/dataset.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "propsense/train/csv.h"
#include "propsense/train/error.h"

namespace propsense::train {
namespace {

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

Table Ramp(Eigen::Index n) {
  Matrix v(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    v(i, 0) = static_cast<double>(i);               // time_s, step 1
    v(i, 1) = std::sin(0.1 * static_cast<double>(i));  // x_m
    v(i, 2) = 2.0 * static_cast<double>(i);            // y_n
  }
  return Table({"time_s", "x_m", "y_n"}, v);
}

DatasetOptions Options(const std::string& division, const std::string& inputs = "x_m") {
  DatasetOptions o;
  o.inputs = ParseInputList(inputs);
  o.outputs = {"y_n"};
  o.division = ParseDivision(division);
  o.seed = 7;
  return o;
}

TEST(ParseInputList, DelayListsFollowTheAtSign) {
  const auto inputs = ParseInputList("pitch_ratio,shaft_speed_rps@0,5,10,torque_nm@3");
  ASSERT_EQ(inputs.size(), 3u);
  EXPECT_EQ(inputs[0].column, "pitch_ratio");
  EXPECT_EQ(inputs[0].delays, std::vector<int>({0}));
  EXPECT_EQ(inputs[1].column, "shaft_speed_rps");
  EXPECT_EQ(inputs[1].delays, std::vector<int>({0, 5, 10}));
  EXPECT_EQ(inputs[2].delays, std::vector<int>({3}));
  EXPECT_EQ(inputs[1].ToString(), "shaft_speed_rps@0,5,10");
  EXPECT_NE(Message([] { ParseInputList("a@x"); }).find("name@DELAY"), std::string::npos);
  EXPECT_NE(Message([] { ParseInputList("a,,b"); }).find("empty name"), std::string::npos);
  EXPECT_NE(Message([] { ParseInputList("a@1,1"); }).find("repeats a delay"), std::string::npos);
}

TEST(ParseDivision, AcceptsEveryFormAndRoundTrips) {
  const DivisionSpec r = ParseDivision("random:0.6,0.2,0.2");
  EXPECT_EQ(r.method, DivisionMethod::kRandom);
  EXPECT_DOUBLE_EQ(r.train, 0.6);
  EXPECT_EQ(ParseDivision(r.ToString()).ToString(), r.ToString());
  EXPECT_DOUBLE_EQ(ParseDivision("random").validation, 0.15);
  EXPECT_EQ(ParseDivision("block:0.5,0.25,0.25").method, DivisionMethod::kBlock);
  EXPECT_EQ(ParseDivision("interleaved:0.7,0.15,0.15").method, DivisionMethod::kInterleaved);
  EXPECT_EQ(ParseDivision("column:split").column, "split");
  const DivisionSpec i = ParseDivision("index:a.txt,b.txt,c.txt");
  EXPECT_EQ(i.train_file, "a.txt");
  EXPECT_EQ(i.test_file, "c.txt");
  EXPECT_EQ(ParseDivision("all").method, DivisionMethod::kAll);
}

TEST(ParseDivision, ErrorsSayWhatWasExpected) {
  EXPECT_EQ(Message([] { ParseDivision("shuffle:0.7,0.15,0.15"); }),
            "division 'shuffle:0.7,0.15,0.15': expected random:TRAIN,VALIDATION,TEST | "
            "block:TRAIN,VALIDATION,TEST | interleaved:TRAIN,VALIDATION,TEST | column:NAME | "
            "index:TRAIN_FILE,VALIDATION_FILE,TEST_FILE | all");
  EXPECT_EQ(Message([] { ParseDivision("random:0.7,0.3"); }),
            "division 'random:0.7,0.3': expected three fractions TRAIN,VALIDATION,TEST after "
            "'random:', got 2");
  EXPECT_EQ(Message([] { ParseDivision("block:0.5,x,0.25"); }),
            "division 'block:0.5,x,0.25': validation fraction 'x' is not a number");
  EXPECT_EQ(Message([] { ParseDivision("random:0.7,0.2,0.2"); }),
            "division 'random:0.7,0.2,0.2': division fractions must sum to 1 (train + validation + "
            "test = 1.0999999999999999)");
  EXPECT_EQ(Message([] { ParseDivision("random:1.5,-0.25,-0.25"); }),
            "division 'random:1.5,-0.25,-0.25': division.train must be in [0, 1]");
  EXPECT_NE(Message([] { ParseDivision("column:"); }).find("column:NAME"), std::string::npos);
  EXPECT_NE(Message([] { ParseDivision("index:a.txt"); }).find("TRAIN_FILE,VALIDATION_FILE"),
            std::string::npos);
}

TEST(BuildDataset, RandomDivisionHasMatlabProportionsAndIsSeeded) {
  const Table t = Ramp(1000);
  const Dataset a = BuildDataset(t, Options("random:0.7,0.15,0.15"));
  EXPECT_EQ(a.train.size(), 700u);
  EXPECT_EQ(a.validation.size(), 150u);
  EXPECT_EQ(a.test.size(), 150u);
  const Dataset b = BuildDataset(t, Options("random:0.7,0.15,0.15"));
  EXPECT_EQ(a.train, b.train);
  EXPECT_EQ(a.test, b.test);
  DatasetOptions other = Options("random:0.7,0.15,0.15");
  other.seed = 8;
  const Dataset c = BuildDataset(t, other);
  EXPECT_NE(a.train, c.train);
  // Every row in exactly one set; rows are spread over the whole file (not a block).
  std::set<Eigen::Index> all(a.train.begin(), a.train.end());
  all.insert(a.validation.begin(), a.validation.end());
  all.insert(a.test.begin(), a.test.end());
  EXPECT_EQ(all.size(), 1000u);
  EXPECT_LT(a.test.front(), 100);
  EXPECT_GT(a.test.back(), 900);
}

TEST(BuildDataset, BlockDivisionIsContiguousInFileOrder) {
  const Dataset d = BuildDataset(Ramp(100), Options("block:0.5,0.25,0.25"));
  ASSERT_EQ(d.train.size(), 50u);
  ASSERT_EQ(d.validation.size(), 25u);
  ASSERT_EQ(d.test.size(), 25u);
  for (std::size_t k = 0; k < 50; ++k) EXPECT_EQ(d.rows[static_cast<std::size_t>(d.train[k])], static_cast<Eigen::Index>(k));
  EXPECT_EQ(d.rows[static_cast<std::size_t>(d.validation.front())], 50);
  EXPECT_EQ(d.rows[static_cast<std::size_t>(d.test.front())], 75);
  EXPECT_DOUBLE_EQ(d.targets(0, d.test.back()), 2.0 * 99);
}

TEST(BuildDataset, InterleavedDivisionKeepsProportionsInEveryStretch) {
  const Dataset d = BuildDataset(Ramp(200), Options("interleaved:0.7,0.15,0.15"));
  EXPECT_EQ(d.train.size(), 140u);
  EXPECT_EQ(d.validation.size(), 30u);
  EXPECT_EQ(d.test.size(), 30u);
  // Every stretch of 20 rows holds validation and test rows.
  for (Eigen::Index start = 0; start < 200; start += 20) {
    int val = 0, test = 0;
    for (const Eigen::Index k : d.validation) val += d.rows[static_cast<std::size_t>(k)] / 20 == start / 20;
    for (const Eigen::Index k : d.test) test += d.rows[static_cast<std::size_t>(k)] / 20 == start / 20;
    EXPECT_GE(val, 2) << start;
    EXPECT_GE(test, 2) << start;
  }
}

TEST(BuildDataset, SplitColumnAssignsRowsAndRejectsUnknownLabels) {
  const Table t = ParseCsv(
      "x_m,y_n,split\n1,2,train\n2,4,validation\n3,6,test\n4,8,train\n5,10,train\n", "s.csv");
  const Dataset d = BuildDataset(t, Options("column:split"));
  EXPECT_EQ(d.train.size(), 3u);
  ASSERT_EQ(d.validation.size(), 1u);
  EXPECT_EQ(d.rows[static_cast<std::size_t>(d.validation[0])], 1);
  EXPECT_EQ(d.rows[static_cast<std::size_t>(d.test[0])], 2);
  const Table bad = ParseCsv("x_m,y_n,split\n1,2,train\n2,4,valid\n3,6,train\n", "b.csv");
  EXPECT_EQ(Message([&] { BuildDataset(bad, Options("column:split")); }),
            "b.csv:3: column 'split': expected train, validation or test, got 'valid'");
}

class IndexFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("propsense_dataset_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(IndexFiles, RowsComeFromTheFilesAndOthersAreUnused) {
  const std::string tr = Write("train.txt", "0\n2\n4\n# comment\n6\n");
  const std::string va = Write("val.txt", "1\n\n3\n");
  const std::string te = Write("test.txt", "5\n");
  const Dataset d = BuildDataset(Ramp(10), Options("index:" + tr + "," + va + "," + te));
  EXPECT_EQ(d.train.size(), 4u);
  EXPECT_EQ(d.validation.size(), 2u);
  EXPECT_EQ(d.test.size(), 1u);
  EXPECT_EQ(d.rows_unassigned, 3);
  EXPECT_EQ(d.rows[static_cast<std::size_t>(d.test[0])], 5);
}

TEST_F(IndexFiles, BadLinesAreReportedWithFileAndLine) {
  const std::string tr = Write("train.txt", "0\n1\n12\n");
  const std::string va = Write("val.txt", "x\n");
  const std::string dup = Write("dup.txt", "1\n");
  const std::string ok = Write("ok.txt", "2\n");
  EXPECT_EQ(Message([&] { BuildDataset(Ramp(10), Options("index:" + tr + "," + ok + ",")); }),
            tr + ":3: row index 12 is outside the data (0..9)");
  EXPECT_EQ(Message([&] { BuildDataset(Ramp(10), Options("index:" + ok + "," + va + ",")); }),
            va + ":1: expected one 0-based row index, got 'x'");
  const std::string tr2 = Write("train2.txt", "0\n1\n3\n");
  EXPECT_EQ(Message([&] { BuildDataset(Ramp(10), Options("index:" + tr2 + "," + dup + ",")); }),
            dup + ": row 1 is already in the train set");
}

TEST(BuildDataset, DelayedFeaturesNeverStraddleGapsSegmentsOrSplits) {
  // 300 rows, time step 1 s with a jump at row 120, and a segment change at row 200.
  const Eigen::Index n = 300;
  Matrix v(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    v(i, 0) = static_cast<double>(i) + (i >= 120 ? 50.0 : 0.0);  // time_s
    v(i, 1) = i >= 200 ? 1.0 : 0.0;                                // segment
    v(i, 2) = 1000.0 + static_cast<double>(i);                     // x_m: its value names its row
    v(i, 3) = std::cos(0.05 * static_cast<double>(i));             // y_n
  }
  const Table t({"time_s", "segment", "x_m", "y_n"}, v);
  const std::vector<Eigen::Index> runs = RunIds(t, {});
  EXPECT_EQ(runs[119], 0);
  EXPECT_EQ(runs[120], 1);
  EXPECT_EQ(runs[199], 1);
  EXPECT_EQ(runs[200], 2);
  for (const std::string division : {"block:0.5,0.25,0.25", "random:0.7,0.15,0.15",
                                     "interleaved:0.6,0.2,0.2"}) {
    const Dataset d = BuildDataset(t, Options(division, "x_m@0,2,5"));
    ASSERT_EQ(d.feature_names, std::vector<std::string>({"x_m", "x_m@2", "x_m@5"}));
    std::vector<Split> split_of_row(static_cast<std::size_t>(n), Split::kUnused);
    for (Split s : {Split::kTrain, Split::kValidation, Split::kTest}) {
      for (const Eigen::Index k : d.indices(s)) split_of_row[static_cast<std::size_t>(d.rows[static_cast<std::size_t>(k)])] = s;
    }
    const std::vector<Split> assigned = AssignSplits(t, ParseDivision(division), 7, 5);
    for (std::size_t k = 0; k < d.rows.size(); ++k) {
      const Eigen::Index row = d.rows[k];
      ASSERT_GE(row, 5);
      for (int delay : {0, 2, 5}) {
        const Eigen::Index f = delay == 0 ? 0 : delay == 2 ? 1 : 2;
        EXPECT_DOUBLE_EQ(d.features(f, static_cast<Eigen::Index>(k)), 1000.0 + static_cast<double>(row - delay));
      }
      for (Eigen::Index j = row - 5; j <= row; ++j) {
        EXPECT_EQ(runs[static_cast<std::size_t>(j)], runs[static_cast<std::size_t>(row)]) << division << " row " << row;
        EXPECT_EQ(assigned[static_cast<std::size_t>(j)], assigned[static_cast<std::size_t>(row)]) << division << " row " << row;
      }
      EXPECT_DOUBLE_EQ(d.targets(0, static_cast<Eigen::Index>(k)), std::cos(0.05 * static_cast<double>(row)));
    }
    // The three run starts lose their first 5 rows.
    EXPECT_GE(d.rows_without_history, 15) << division;
    EXPECT_EQ(static_cast<Eigen::Index>(d.rows.size()) + d.rows_without_history +
                  d.rows_straddling_splits + d.rows_unassigned, n);
    // Chunked assignment keeps most of the data with random division.
    EXPECT_GT(d.rows.size(), 240u) << division;
  }
}

TEST(BuildDataset, BadInputsAreRejectedWithClearMessages) {
  const Table t = Ramp(50);
  DatasetOptions o = Options("random");
  o.inputs = ParseInputList("speed_mps");
  EXPECT_NE(Message([&] { BuildDataset(t, o); }).find("no column 'speed_mps'"), std::string::npos);
  o = Options("random");
  o.inputs = ParseInputList("x_m,y_n");
  EXPECT_EQ(Message([&] { BuildDataset(t, o); }), "column 'y_n' is both an input and an output");
  EXPECT_NE(Message([&] { BuildDataset(Ramp(3), Options("random")); }).find("too few rows"),
            std::string::npos);
  Table constant = Ramp(50);
  constant.MutableColumn("x_m").setConstant(4.0);
  EXPECT_NE(Message([&] { BuildDataset(constant, Options("random")); }).find("every input is constant"),
            std::string::npos);
  const Table with_nan = ParseCsv("x_m,y_n\n1,2\n2,nan\n3,4\n4,5\n", "n.csv",
                                  CsvReadOptions{{"split"}, {}, true});
  EXPECT_EQ(Message([&] { BuildDataset(with_nan, Options("all")); }),
            "n.csv:3: column 'y_n': expected a finite number, got nan");
}

// The run-boundary rules of tapped delays (dataset.h), each at its edge: a time step <= 0
// (equal or decreasing time) starts a run, a step of exactly gap_factor (1.5) times the median
// positive step does not, the next double above it does.
TEST(RunIds, TimeStepsAtOrBelowZeroAndAboveOneAndAHalfMediansStartARun) {
  const double just_above = std::nextafter(21.5, 22.0);  // 21.5 - 20 is exactly 1.5; this is not
  const std::vector<double> time = {0, 1, 2, 3, 3, 4, 3.5, 4.5, 5.5, 7.0, 8.0, 9.0,
                                    10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, just_above, 22.5};
  //                        run:  0  0  0  0  1  1  2    2    2    2    2    2 ...  2, 3, 3
  Matrix v(static_cast<Eigen::Index>(time.size()), 1);
  for (std::size_t i = 0; i < time.size(); ++i) v(static_cast<Eigen::Index>(i), 0) = time[i];
  const Table t({"time_s"}, v);
  const std::vector<Eigen::Index> runs = RunIds(t, {});
  // Median of the positive steps: 1 (all but 1.5 and 1.5 + 3.6e-15 are 1), so the gap is 1.5.
  EXPECT_EQ(runs[3], 0);
  EXPECT_EQ(runs[4], 1);   // step 0: a repeated time starts a run
  EXPECT_EQ(runs[6], 2);   // step -0.5: time going back starts a run
  EXPECT_EQ(runs[9], 2);   // step 7.0 - 5.5 = 1.5 exactly: not a gap
  EXPECT_EQ(runs[22], 2);
  EXPECT_EQ(runs[23], 3);  // step 1.5 + 3.6e-15: a gap
  EXPECT_EQ(runs[24], 3);
  // The factor is an option: at 1.4 the exact 1.5 step is a gap as well.
  TimeSeriesOptions tighter;
  tighter.gap_factor = 1.4;
  EXPECT_EQ(RunIds(t, tighter)[9], 3);
}

// The first rows of a run, without the full history of the largest delay D, give no sample: with
// runs starting at rows 0, 40 and 43 (a run of 3 rows, shorter than D + 1 = 5) and division
// "all", exactly D rows per run of at least D rows and the whole short run have no sample; each
// run's first sample is its row D, its delayed feature the run's first row.
TEST(BuildDataset, TheFirstDelayRowsOfEveryRunGiveNoSample) {
  const Eigen::Index n = 80;
  Matrix v(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    v(i, 0) = static_cast<double>(i) + (i >= 40 ? 100.0 : 0.0) + (i >= 43 ? 100.0 : 0.0);  // time_s
    v(i, 1) = 1000.0 + static_cast<double>(i);  // x_m names its row
    v(i, 2) = std::sin(0.1 * static_cast<double>(i));
  }
  const Table t({"time_s", "x_m", "y_n"}, v);
  const Dataset d = BuildDataset(t, Options("all", "x_m@0,4"));
  EXPECT_EQ(d.max_delay, 4);
  EXPECT_EQ(d.rows_without_history, 4 + 3 + 4);
  EXPECT_EQ(static_cast<Eigen::Index>(d.rows.size()), n - 11);
  EXPECT_EQ(d.rows_straddling_splits, 0);
  // First samples: run 0 at row 4, run 2 (rows 43..79) at row 47; nothing from rows 40..42.
  ASSERT_FALSE(d.rows.empty());
  EXPECT_EQ(d.rows.front(), 4);
  EXPECT_DOUBLE_EQ(d.features(1, 0), 1000.0);  // x_m@4 of row 4 is row 0
  for (std::size_t k = 0; k < d.rows.size(); ++k) {
    EXPECT_FALSE(d.rows[k] >= 40 && d.rows[k] < 47) << "row " << d.rows[k];
  }
  const auto first_of_last_run = std::find(d.rows.begin(), d.rows.end(), Eigen::Index{47});
  ASSERT_NE(first_of_last_run, d.rows.end());
  EXPECT_DOUBLE_EQ(d.features(1, first_of_last_run - d.rows.begin()), 1043.0);
  // BuildFeatures (what predict uses) applies the same rule.
  const Features f = BuildFeatures(t, ParseInputList("x_m@0,4"), {});
  EXPECT_EQ(f.rows, d.rows);
}

TEST(BuildFeatures, UsesEveryRowWithFullHistory) {
  const Table t = Ramp(20);
  const Features f = BuildFeatures(t, ParseInputList("x_m@0,3"), {});
  ASSERT_EQ(f.rows.size(), 17u);
  EXPECT_EQ(f.rows.front(), 3);
  EXPECT_DOUBLE_EQ(f.values(1, 0), std::sin(0.0));
  EXPECT_DOUBLE_EQ(f.values(0, 0), std::sin(0.3));
}

}  // namespace
}  // namespace propsense::train
