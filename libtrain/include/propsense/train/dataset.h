#pragma once
// From a Table to what a trainer needs: raw input features (with tapped delays) and targets as
// samples-as-columns matrices, and the training / validation / test division.
//
// Tapped delays. An input may carry delays in samples ("shaft_speed_rps@0,5,10" gives the
// features shaft_speed_rps, shaft_speed_rps@5 and shaft_speed_rps@10, the value 0, 5 and 10
// rows earlier). A sample at row i with largest delay D is formed only when rows i-D..i lie in
// one *run* and in one split:
//   - a run ends at a time gap: the time column (default `time_s`, when the table has it) steps
//     by <= 0 or by more than gap_factor (1.5) times the median positive step;
//   - a run ends where the segment column (default `segment`, numeric or text; use it to mark
//     the boundaries of concatenated files) changes value;
//   - a window that touches rows of two splits (or unassigned rows) is dropped, so no held-out
//     sample sees a training row through its delays and vice versa.
// With delays, random and interleaved divisions assign chunks of consecutive rows (default
// 10 (D + 1) rows) instead of single rows, so most windows stay inside one split.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "propsense/train/objective.h"
#include "propsense/train/table.h"

namespace propsense::train {

struct InputSpec {
  std::string column;
  std::vector<int> delays = {0};  // in samples, ascending, each >= 0
  int max_delay() const;
  std::string ToString() const;   // "name" or "name@0,5,10"
};
// Feature name of column at a delay: "name" for 0, "name@5" otherwise.
std::string FeatureName(const std::string& column, int delay);
// Parses a comma-separated input list in which a delay list follows '@':
// "a,b@0,5,10,c" -> a, b (delays 0 5 10), c. A token of digits only continues the delay list of
// the previous input that had '@'. Throws InputError naming the bad token.
std::vector<InputSpec> ParseInputList(std::string_view text);
// Comma-separated names; throws InputError on an empty name.
std::vector<std::string> ParseNameList(std::string_view text, std::string_view what);

enum class DivisionMethod {
  kRandom,       // MATLAB dividerand (seeded)
  kBlock,        // divideblock: contiguous train, validation, test in file order
  kInterleaved,  // divideint: the splits interleaved in file order at the given proportions
  kColumn,       // a text column holding train / validation / test
  kIndex,        // divideind from three files of 0-based row indices, one per line
  kAll,          // dividetrain: every row trains
};
std::string_view ToString(DivisionMethod method);

struct DivisionSpec {
  DivisionMethod method = DivisionMethod::kRandom;
  double train = 0.70, validation = 0.15, test = 0.15;  // random, block, interleaved
  std::string column;                                   // kColumn
  std::string train_file, validation_file, test_file;   // kIndex
  // Rows per assignment unit for random / interleaved; 0: 1 without delays, 10 (D + 1) with.
  int chunk_rows = 0;
  bool IsValid(std::string* error) const;
  // Round-trips with ParseDivision.
  std::string ToString() const;
};
// Parses "random:0.7,0.15,0.15 | block:0.5,0.25,0.25 | interleaved:0.7,0.15,0.15 |
// column:NAME | index:TRAIN_FILE,VALIDATION_FILE,TEST_FILE | all"; "random", "block" and
// "interleaved" alone take 0.7/0.15/0.15. Throws InputError saying what was expected.
DivisionSpec ParseDivision(std::string_view text);

struct TimeSeriesOptions {
  std::string time_column = "time_s";      // ignored when absent from the table
  double gap_factor = 1.5;                 // gap: step <= 0 or > gap_factor * median step
  std::string segment_column = "segment";  // ignored when absent
  bool IsValid(std::string* error) const;
};

struct DatasetOptions {
  std::vector<InputSpec> inputs;
  std::vector<std::string> outputs;
  DivisionSpec division;
  std::uint64_t seed = 1;  // random division
  TimeSeriesOptions time_series;
  bool IsValid(std::string* error) const;
};

enum class Split : std::int8_t { kUnused = -1, kTrain = 0, kValidation = 1, kTest = 2 };
std::string_view ToString(Split split);

struct Dataset {
  std::vector<InputSpec> inputs;
  std::vector<std::string> feature_names;  // one per features row
  std::vector<std::string> outputs;
  int max_delay = 0;
  Matrix features;                  // raw, features x samples
  Matrix targets;                   // raw, outputs x samples
  std::vector<Eigen::Index> rows;   // table row of each sample (column)
  std::vector<Eigen::Index> train, validation, test;  // sample indices, ascending
  // Rows of the table that became no sample: no full delay history in their run, or a window
  // across two splits, or not assigned to any split.
  Eigen::Index rows_without_history = 0;
  Eigen::Index rows_straddling_splits = 0;
  Eigen::Index rows_unassigned = 0;
  const std::vector<Eigen::Index>& indices(Split split) const;
  // The given columns of m (features or targets).
  static Matrix Columns(const Matrix& m, const std::vector<Eigen::Index>& columns);
};

// Throws InputError: unknown column, a column both input and output, a non-finite value (with
// the file line), too few rows for the division, every input constant on the training rows.
Dataset BuildDataset(const Table& table, const DatasetOptions& options);

// Split of every table row under a division (before delays are considered).
std::vector<Split> AssignSplits(const Table& table, const DivisionSpec& division,
                                std::uint64_t seed, int max_delay);
// Run number of every row (see the header comment); runs are contiguous.
std::vector<Eigen::Index> RunIds(const Table& table, const TimeSeriesOptions& options);

// Features for inference: every row with its full delay history inside its run.
struct Features {
  Matrix values;                   // features x usable rows
  std::vector<Eigen::Index> rows;  // table row of each column
};
Features BuildFeatures(const Table& table, const std::vector<InputSpec>& inputs,
                       const TimeSeriesOptions& options);

}  // namespace propsense::train
