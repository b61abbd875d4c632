#pragma once
// The training facade: Table + TrainOptions -> TrainReport (model, summary, per-epoch record).
// Builds the dataset (inputs with delays, division), fits the scalers on the training samples,
// builds the network objective, runs Minimize (or incremental BP) K times from different seeds
// in parallel, keeps the restart with the lowest validation error, and reports the spread.
// Defaults follow MATLAB fitnet(10): tansig hidden layer of 10, purelin output, mapminmax on
// inputs and outputs with removeconstantrows, dividerand 0.7/0.15/0.15, trainlm, max_fail 6.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "propsense/train/checkpoint.h"
#include "propsense/train/dataset.h"
#include "propsense/train/incremental.h"
#include "propsense/train/metrics.h"
#include "propsense/train/minimizer.h"
#include "propsense/train/parallel.h"
#include "propsense/train/model.h"
#include "propsense/train/network.h"
#include "propsense/train/scaler.h"
#include "propsense/train/table.h"

namespace propsense::train {

struct TrainOptions {
  // Data.
  std::vector<InputSpec> inputs;
  std::vector<std::string> outputs;
  DivisionSpec division;  // random 0.70 / 0.15 / 0.15
  TimeSeriesOptions time_series;
  // Network.
  std::vector<int> hidden_sizes = {10};  // {} : no hidden layer (linear model)
  Activation hidden_activation = Activation::kTanh;
  Activation output_activation = Activation::kLinear;
  bool shortcut = false;
  // MATLAB's initnw, as fitnet (and NNT 4) initialise; kNguyenWidrow is the 1990 paper's.
  Initialization initialization = Initialization::kNguyenWidrowMatlab;
  double initialization_range = 0.5;  // kUniform only
  // Scaling (fitted on the training samples only).
  ScalerOptions input_scaling;   // mapminmax [-1, 1], removeconstantrows
  ScalerOptions output_scaling;  // the same
  double regularization = 0.0;   // MATLAB performParam.regularization
  // Training.
  bool incremental = false;      // on-line BP instead of Minimize
  MinimizerOptions minimizer = DefaultMinimizer();  // trainlm (fitnet default)
  IncrementalOptions incremental_options;  // its `stopping` is replaced by minimizer.stopping
  std::uint64_t seed = 1;        // division, and restart k initialises from seed + k
  int restarts = 1;              // in [1, kMaxRestarts]
  int threads = 0;               // 0: one per core (at most `restarts`); <= kMaxThreads
  // Threads inside one training's cost, gradient and normal-equation evaluations
  // (NetworkObjectiveOptions::threads): 1 = the restart's own thread; 0 = one per core. The
  // result is bit-identical for a given count (fixed-order reduction), so it belongs to the
  // options a checkpoint checks. Each of the `threads` restart threads starts this many.
  int training_threads = 1;      // in [0, kMaxThreads]
  static constexpr int kMaxRestarts = 100000;
  static constexpr int kMaxThreads = 1024;
  // Starts the restart threads; a start that fails leaves its restarts to the others
  // (parallel.h). Replaceable for tests.
  ThreadStarter start_thread = StartStdThread;
  // Provenance written into the model.
  std::string data_source;
  std::string data_hash;         // FNV-1a 64 hex of the CSV bytes; empty: of FormatCsv(table)
  // Called once per epoch of every restart (serialised by a mutex); false stops that restart.
  std::function<bool(int restart, const EpochRecord&)> on_epoch;

  // Start from given weights (`propsense train --init`): the model's weights and, unless
  // refit_scalers, its scalers. Its architecture must be the one these options build (inputs
  // with delays, outputs, hidden sizes, activations, shortcut, scaling method, kept features),
  // else InputError naming the field. Only with restarts == 1: every restart would start from
  // the same weights, and a deterministic trainer would train the same network K times.
  std::optional<Model> initial_model;
  bool refit_scalers = false;  // fit the scalers on this data instead of using the model's
  // Checkpoint and resume (checkpoint.h). checkpoint_path empty: no checkpoint file. Every
  // restart writes the whole file (all restarts) every checkpoint_every epochs (0: only when
  // interrupted) and when it finishes.
  std::string checkpoint_path;
  int checkpoint_every = 0;
  std::string checkpoint_command;  // stored in the checkpoint as is (TrainingCheckpoint::command)
  // Raised (e.g. by a SIGINT handler): every restart stops at its next epoch end with
  // kInterrupted, restarts not begun are left pending, the checkpoint is written and the
  // report says interrupted (its model is the best of what was trained).
  const std::atomic<bool>* interrupt = nullptr;
  // Continue the run this checkpoint was written by: TrainingFingerprint must match (else
  // InputError naming the option), finished restarts are taken as they are, running ones
  // resume bit for bit, pending ones start.
  std::optional<TrainingCheckpoint> resume;
  std::string resume_source;  // the checkpoint's file name, for messages

  static MinimizerOptions DefaultMinimizer();
  // MATLAB 2002 (NNT 4) defaults through MatlabLegacy2002Options (minimizer.h): for the CG
  // family (traincgf/p/b) epochs 100, max_fail 5, min_grad 1e-6, with NNT 4's stop at
  // numFail > max_fail stored as max_fail = 6 (propsense stops at val_fail >= max_fail), and
  // NNT 4's srchcha; trainlm's and trainbr's kLegacy forms; other algorithms keep today's
  // defaults. Apply after choosing minimizer.algorithm; replaces minimizer.stopping and sets
  // the line search's and LM's release (their other parameters are kept).
  static TrainOptions MatlabLegacy2002(
      Algorithm algorithm = Algorithm::kConjugateGradientFletcherReeves);
  void ApplyMatlabLegacy2002();
  // MATLAB 2008 (NNT 6) through Matlab2008Options: trainlm's and trainbr's kLegacy forms,
  // everything else as today (R2012b). Sets only levenberg_marquardt.release.
  static TrainOptions Matlab2008(Algorithm algorithm = Algorithm::kLevenbergMarquardt);
  void ApplyMatlab2008();
  std::string AlgorithmName() const;  // "trainlm", ..., or "incremental"
  bool IsValid(std::string* error) const;
};

struct RestartOutcome {
  std::uint64_t seed = 0;
  StopReason stop_reason = StopReason::kNone;
  std::string message;
  int epochs = 0;
  int best_epoch = 0;
  double training_time_s = 0.0;
  double train_perf = 0.0;       // MSE on scaled targets at the returned weights
  double validation_perf = 0.0;  // NaN when there is no validation set
  double test_perf = 0.0;        // NaN when there is no test set
};

struct SplitMetrics {
  Split split = Split::kTrain;
  Eigen::Index count = 0;
  std::vector<RegressionMetrics> outputs;  // per output, in the output's own units
};

struct TrainReport {
  bool success = false;          // false: every restart diverged or was invalid; no model
  std::string message;
  Model model;
  TrainingSummary summary;       // of the kept restart, with its per-epoch record
  int best_restart = 0;
  std::vector<RestartOutcome> restarts;
  double test_perf_mean = 0.0;   // over the usable restarts
  double test_perf_sd = 0.0;     // sample standard deviation (0 for one restart)
  std::vector<std::string> removed_inputs;   // constant features dropped (removeconstantrows)
  std::vector<std::string> removed_outputs;
  Eigen::Index num_train = 0, num_validation = 0, num_test = 0;
  std::vector<SplitMetrics> metrics;  // train, validation, test (non-empty sets only)
  double training_time_s = 0.0;  // wall time of all restarts
  int threads_used = 1;          // the restarts ran on this many threads (the caller included)
  bool thread_start_failed = false;  // fewer threads than asked could be started
  bool interrupted = false;      // TrainOptions::interrupt stopped the run; resume to finish it
  int restarts_pending = 0;      // restarts not begun when interrupted
  const RestartOutcome& best() const { return restarts.at(static_cast<std::size_t>(best_restart)); }
};

// Every option that changes the trained weights, with its value as exact text (doubles as hex
// floats), and the data's hash; a checkpoint records it and a resume must match it. Not in it:
// threads, the checkpoint options, hooks. data_hash: TrainOptions::data_hash or the table's.
Fingerprint TrainingFingerprint(const TrainOptions& options, const std::string& data_hash);

// Throws InputError for invalid options or data (messages name the field or column). Numerical
// failure is reported in the result (success == false), never thrown.
TrainReport TrainNetwork(const Table& table, const TrainOptions& options);

// Per-epoch record as a table: epoch, time_s, train_perf, validation_perf, test_perf,
// gradient_norm, step, mu, lambda, validation_failures.
Table TrainingRecordTable(const std::vector<EpochRecord>& record);

// One JSON object: stop_reason, epochs, training_time_s, best_epoch, train_perf, validation_perf,
// test_perf, algorithm, restarts (with spread), sample counts, removed inputs, per-split metrics.
std::string TrainReportToJson(const TrainReport& report);
// Metrics per output as one JSON object.
std::string EvaluationReportToJson(const EvaluationReport& report);

}  // namespace propsense::train

namespace propsense::train {
// "10" -> {10}; "10,5" -> {10, 5}; "0" -> {} (no hidden layer: a linear model with purelin output).
// Throws InputError naming the bad size.
std::vector<int> ParseHiddenSizes(std::string_view text);
}  // namespace propsense::train

namespace propsense::train {
// Reads a data CSV strictly, keeping `split`, `segment` and `extra_text_columns` as text, and
// returns the FNV-1a 64 hash of its bytes in *fnv1a64 (when not null) for the model file.
Table ReadDataCsv(const std::string& path, const std::vector<std::string>& extra_text_columns = {},
                  std::string* fnv1a64 = nullptr);
}  // namespace propsense::train
