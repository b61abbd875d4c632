#include "propsense/train/trainer.h"

#include "propsense/train/parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "propsense/train/atomic_file.h"
#include "propsense/train/csv.h"
#include "propsense/train/error.h"
#include "propsense/train/network_objective.h"
#include "propsense/version.h"

namespace propsense::train {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

double Mse(NetworkObjective* objective, const Eigen::Ref<const Vector>& x) {
  if (objective == nullptr) return kNan;
  double cost = kNan;
  if (!objective->Evaluate(x, &cost, nullptr)) return kNan;
  return cost;
}

struct RestartRun {
  RestartOutcome outcome;
  TrainingSummary summary;
  Vector weights;
};

std::vector<std::string> Pick(const std::vector<std::string>& names,
                              const std::vector<Eigen::Index>& rows) {
  std::vector<std::string> out;
  for (const Eigen::Index r : rows) out.push_back(names[static_cast<std::size_t>(r)]);
  return out;
}

std::string X(double v) { return FormatExactDouble(v); }

[[noreturn]] void InitMismatch(const std::string& field, const std::string& model_value,
                               const std::string& run_value) {
  throw InputError("--init model: " + field + " differs: the model has " + model_value +
                   ", this run has " + run_value);
}

// The --init model's inputs (with delays) and outputs against this run's.
void CheckInitialModelColumns(const Model& model, const Dataset& ds) {
  const auto mismatch = InitMismatch;
  auto join = [](const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) {
    if (!out.empty()) out += ',';
    out += n;
  }
    return out.empty() ? std::string("(none)") : out;
  };
  std::vector<std::string> model_inputs, run_inputs;
  for (const auto& in : model.inputs) model_inputs.push_back(in.ToString());
  for (const auto& in : ds.inputs) run_inputs.push_back(in.ToString());
  if (model_inputs != run_inputs) mismatch("inputs", join(model_inputs), join(run_inputs));
  if (model.outputs != ds.outputs) mismatch("outputs", join(model.outputs), join(ds.outputs));
}

// The --init model against the architecture these options build.
void CheckInitialModel(const Model& model, const TrainOptions& options, const NetworkSpec& spec,
                       const Scaler& in_scaler, const Scaler& out_scaler) {
  const auto mismatch = InitMismatch;
  auto sizes = [](const std::vector<int>& h) {
    std::string out;
    for (const int v : h) {
    if (!out.empty()) out += ',';
    out += std::to_string(v);
  }
    return out.empty() ? std::string("0") : out;
  };
  if (model.network.hidden_sizes != spec.hidden_sizes) {
    mismatch("hidden sizes", sizes(model.network.hidden_sizes), sizes(spec.hidden_sizes));
  }
  for (std::size_t l = 0; l < spec.hidden_sizes.size(); ++l) {
    if (model.network.hidden_activation(l) != spec.hidden_activation(l)) {
      mismatch("hidden activation of layer " + std::to_string(l + 1),
               std::string(ToString(model.network.hidden_activation(l))),
               std::string(ToString(spec.hidden_activation(l))));
    }
  }
  if (model.network.output_activation != spec.output_activation) {
    mismatch("output activation", std::string(ToString(model.network.output_activation)),
             std::string(ToString(spec.output_activation)));
  }
  if (model.network.shortcut != spec.shortcut) {
    mismatch("shortcut", model.network.shortcut ? "on" : "off", spec.shortcut ? "on" : "off");
  }
  if (model.input_scaler.method != options.input_scaling.method) {
    mismatch("input scaling", std::string(ToString(model.input_scaler.method)),
             std::string(ToString(options.input_scaling.method)));
  }
  if (model.output_scaler.method != options.output_scaling.method) {
    mismatch("output scaling", std::string(ToString(model.output_scaler.method)),
             std::string(ToString(options.output_scaling.method)));
  }
  // With refit scalers, the constant features dropped on this data must be the model's.
  if (model.network.num_inputs != in_scaler.num_kept()) {
    mismatch("number of network inputs (features kept after removeconstantrows)",
             std::to_string(model.network.num_inputs), std::to_string(in_scaler.num_kept()));
  }
  if (model.network.num_outputs != out_scaler.num_kept()) {
    mismatch("number of network outputs (outputs kept after removeconstantrows)",
             std::to_string(model.network.num_outputs), std::to_string(out_scaler.num_kept()));
  }
  if (model.weights.size() != spec.num_parameters()) {
    mismatch("number of weights", std::to_string(model.weights.size()),
             std::to_string(spec.num_parameters()));
  }
}

}  // namespace

Fingerprint TrainingFingerprint(const TrainOptions& o, const std::string& data_hash) {
  Fingerprint f;
  auto add = [&f](std::string name, std::string value) { f.emplace_back(std::move(name), std::move(value)); };
  std::string inputs;
  for (const auto& in : o.inputs) {
    if (!inputs.empty()) inputs += ';';
    inputs += in.ToString();
  }
  add("inputs", inputs);
  std::string outputs;
  for (const auto& out : o.outputs) {
    if (!outputs.empty()) outputs += ',';
    outputs += out;
  }
  add("outputs", outputs);
  add("data_hash", data_hash);
  add("division", o.division.ToString());
  add("time_series", o.time_series.time_column + ";" + X(o.time_series.gap_factor) + ";" +
                         o.time_series.segment_column);
  std::string hidden;
  for (const int h : o.hidden_sizes) {
    if (!hidden.empty()) hidden += ',';
    hidden += std::to_string(h);
  }
  add("hidden_sizes", hidden.empty() ? "0" : hidden);
  add("hidden_activation", std::string(ToString(o.hidden_activation)));
  add("output_activation", std::string(ToString(o.output_activation)));
  add("shortcut", o.shortcut ? "1" : "0");
  add("initialization", std::string(ToString(o.initialization)) + ";" + X(o.initialization_range));
  for (const auto* scaling : {&o.input_scaling, &o.output_scaling}) {
    add(scaling == &o.input_scaling ? "input_scaling" : "output_scaling",
        std::string(ToString(scaling->method)) + ";" + X(scaling->y_min) + ";" + X(scaling->y_max) +
            ";" + X(scaling->y_mean) + ";" + X(scaling->y_std) + ";" +
            (scaling->remove_constant_rows ? "1" : "0") + ";" + X(scaling->max_range));
  }
  add("regularization", X(o.regularization));
  add("training_threads", std::to_string(o.training_threads));
  add("algorithm", o.AlgorithmName());
  const MinimizerOptions& m = o.minimizer;
  const StoppingCriteria& st = m.stopping;
  add("epochs", std::to_string(st.max_epochs));
  add("goal", X(st.goal));
  add("time", X(st.max_time_s));
  add("min_grad", st.min_gradient ? X(*st.min_gradient) : "default");
  add("max_fail", st.max_fail ? std::to_string(*st.max_fail) : "default");
  add("validation_rule", std::string(ToString(st.validation_rule)) + ";" + X(st.rule_alpha) + ";" +
                             std::to_string(st.rule_strips) + ";" + std::to_string(st.strip_length) +
                             ";" + X(st.min_training_progress));
  add("line_search", m.line_search ? std::string(ToString(*m.line_search)) : "default");
  const LineSearchOptions& ls = m.line_search_options;
  add("line_search_options", X(ls.scale_tolerance) + ";" + X(ls.alpha) + ";" + X(ls.beta) + ";" +
                                 X(ls.delta) + ";" + X(ls.gamma) + ";" + X(ls.low_limit) + ";" +
                                 X(ls.up_limit) + ";" + X(ls.max_step) + ";" + X(ls.min_step) +
                                 ";" + X(ls.bmax) + ";" + std::to_string(ls.max_iterations) +
                                 ";release " + std::to_string(static_cast<int>(ls.matlab_release)));
  const GradientDescentOptions& gd = m.gradient_descent;
  add("gradient_descent", X(gd.learning_rate) + ";" + X(gd.momentum) + ";" + X(gd.lr_increase) +
                              ";" + X(gd.lr_decrease) + ";" + X(gd.max_perf_increase));
  const RpropOptions& rp = m.rprop;
  add("rprop", std::to_string(static_cast<int>(rp.variant)) + ";" + X(rp.delta_increase) + ";" +
                   X(rp.delta_decrease) + ";" + X(rp.delta_initial) + ";" + X(rp.delta_max) + ";" +
                   X(rp.delta_min) + ";" + X(rp.delta_initial_random_low) + ";" +
                   X(rp.delta_initial_random_high) +
                   (rp.previous_gradient_starts_as_gradient ? "" : ";g_prev 0"));
  add("scg", X(m.scg.sigma) + ";" + X(m.scg.lambda) + ";" + X(m.scg.mu));
  const LevenbergMarquardtOptions& lm = m.levenberg_marquardt;
  add("levenberg_marquardt", X(lm.mu) + ";" + X(lm.mu_decrease) + ";" + X(lm.mu_increase) + ";" +
                                 X(lm.mu_max) + ";" + (m.initial_mu ? X(*m.initial_mu) : "default") +
                                 ";release " + std::to_string(static_cast<int>(lm.release)) +
                                 (lm.use_lapack ? "" : ";eigen llt"));
  add("lbfgs", std::to_string(m.lbfgs.history));
  const IncrementalOptions& inc = o.incremental_options;
  add("incremental", X(inc.learning_rate) + ";" + X(inc.momentum) + ";" + (inc.shuffle ? "1" : "0"));
  add("seed", std::to_string(o.seed));
  add("restarts", std::to_string(o.restarts));
  add("initial_model", o.initial_model ? Fnv1a64Hex(ModelToJson(*o.initial_model)) : "none");
  add("refit_scalers", o.refit_scalers ? "1" : "0");
  return f;
}

std::vector<int> ParseHiddenSizes(std::string_view text) {
  const std::vector<std::string> parts = ParseNameList(text, "hidden sizes");
  if (parts.size() == 1 && parts[0] == "0") return {};
  std::vector<int> sizes;
  for (const std::string& part : parts) {
    double v = 0.0;
    if (!ParseDouble(part, &v) || v != std::floor(v) || v < 1 || v > 100000) {
      throw InputError("hidden sizes '" + std::string(text) + "': '" + part +
                       "' is not a layer size (an integer >= 1; use 0 alone for no hidden layer)");
    }
    sizes.push_back(static_cast<int>(v));
  }
  return sizes;
}

MinimizerOptions TrainOptions::DefaultMinimizer() {
  MinimizerOptions m;
  m.algorithm = Algorithm::kLevenbergMarquardt;  // fitnet's trainFcn
  return m;
}

void TrainOptions::ApplyMatlabLegacy2002() {
  const MinimizerOptions legacy = MatlabLegacy2002Options(minimizer.algorithm);
  minimizer.stopping = legacy.stopping;
  minimizer.line_search_options.matlab_release = legacy.line_search_options.matlab_release;
  minimizer.levenberg_marquardt.release = legacy.levenberg_marquardt.release;
}

void TrainOptions::ApplyMatlab2008() {
  minimizer.levenberg_marquardt.release =
      Matlab2008Options(minimizer.algorithm).levenberg_marquardt.release;
}

TrainOptions TrainOptions::Matlab2008(Algorithm algorithm) {
  TrainOptions options;
  options.minimizer.algorithm = algorithm;
  options.ApplyMatlab2008();
  return options;
}

TrainOptions TrainOptions::MatlabLegacy2002(Algorithm algorithm) {
  TrainOptions options;
  options.minimizer.algorithm = algorithm;
  options.ApplyMatlabLegacy2002();
  return options;
}

std::string TrainOptions::AlgorithmName() const {
  return incremental ? std::string("incremental") : std::string(MatlabName(minimizer.algorithm));
}

bool TrainOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  for (const int h : hidden_sizes) {
    if (h < 1) return fail("train.hidden_sizes: every layer needs >= 1 neuron (use {} for none)");
  }
  if (restarts < 1 || restarts > kMaxRestarts) {
    return fail("train.restarts must be in [1, " + std::to_string(kMaxRestarts) + "], got " +
                std::to_string(restarts));
  }
  if (threads < 0 || threads > kMaxThreads) {
    return fail("train.threads must be in [0, " + std::to_string(kMaxThreads) + "], got " +
                std::to_string(threads));
  }
  if (training_threads < 0 || training_threads > kMaxThreads) {
    return fail("train.training_threads must be in [0, " + std::to_string(kMaxThreads) +
                "], got " + std::to_string(training_threads));
  }
  if (!(regularization >= 0.0 && regularization <= 1.0)) {
    return fail("train.regularization must be in [0, 1]");
  }
  if (!(initialization_range > 0.0) || !std::isfinite(initialization_range)) {
    return fail("train.initialization_range must be finite and > 0");
  }
  std::string sub;
  if (!input_scaling.IsValid(&sub)) return fail("train.input_scaling: " + sub);
  if (!output_scaling.IsValid(&sub)) return fail("train.output_scaling: " + sub);
  if (!minimizer.IsValid(&sub)) return fail(sub);
  if (initial_model && restarts != 1) {
    return fail("train.restarts must be 1 with an initial model (--init): every restart would "
                "start from the same weights; got " + std::to_string(restarts));
  }
  if (checkpoint_every < 0) {
    return fail("train.checkpoint_every must be >= 0, got " + std::to_string(checkpoint_every));
  }
  if (checkpoint_every > 0 && checkpoint_path.empty()) {
    return fail("train.checkpoint_every needs a checkpoint path (--checkpoint FILE)");
  }
  if (incremental) {
    IncrementalOptions inc = incremental_options;
    inc.stopping = minimizer.stopping;
    if (!inc.IsValid(&sub)) return fail(sub);
  }
  return true;
}

TrainReport TrainNetwork(const Table& table, const TrainOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);

  DatasetOptions data_options;
  data_options.inputs = options.inputs;
  data_options.outputs = options.outputs;
  data_options.division = options.division;
  data_options.seed = options.seed;
  data_options.time_series = options.time_series;
  const Dataset ds = BuildDataset(table, data_options);

  TrainReport report;
  report.num_train = static_cast<Eigen::Index>(ds.train.size());
  report.num_validation = static_cast<Eigen::Index>(ds.validation.size());
  report.num_test = static_cast<Eigen::Index>(ds.test.size());

  // Scalers from the training samples only (MATLAB processes with the training settings).
  const Matrix train_x_raw = Dataset::Columns(ds.features, ds.train);
  const Matrix train_y_raw = Dataset::Columns(ds.targets, ds.train);
  if (options.initial_model) CheckInitialModelColumns(*options.initial_model, ds);
  const bool model_scalers = options.initial_model && !options.refit_scalers;
  const Scaler in_scaler =
      model_scalers ? Scaler::FromParameters(options.initial_model->input_scaler)
                    : Scaler::Fit(train_x_raw, options.input_scaling, ds.feature_names);
  const Scaler out_scaler =
      model_scalers ? Scaler::FromParameters(options.initial_model->output_scaler)
                    : Scaler::Fit(train_y_raw, options.output_scaling, ds.outputs);
  if (model_scalers && (in_scaler.parameters().kept.size() != ds.feature_names.size() ||
                        out_scaler.parameters().kept.size() != ds.outputs.size())) {
    throw InputError("--init model: its scalers cover " +
                     std::to_string(in_scaler.parameters().kept.size()) + " features and " +
                     std::to_string(out_scaler.parameters().kept.size()) +
                     " outputs, this run has " + std::to_string(ds.feature_names.size()) +
                     " and " + std::to_string(ds.outputs.size()));
  }
  report.removed_inputs = Pick(ds.feature_names, in_scaler.removed_rows());
  report.removed_outputs = Pick(ds.outputs, out_scaler.removed_rows());
  if (out_scaler.num_kept() == 0) {
    throw InputError(table.source() + ": every output is constant on the training rows");
  }

  Matrix x_scaled[3], y_scaled[3];
  const std::vector<Eigen::Index>* sets[3] = {&ds.train, &ds.validation, &ds.test};
  for (int s = 0; s < 3; ++s) {
    in_scaler.Apply(Dataset::Columns(ds.features, *sets[s]), &x_scaled[s]);
    out_scaler.Apply(Dataset::Columns(ds.targets, *sets[s]), &y_scaled[s]);
  }

  NetworkSpec spec;
  spec.num_inputs = static_cast<int>(in_scaler.num_kept());
  spec.hidden_sizes = options.hidden_sizes;
  spec.num_outputs = static_cast<int>(out_scaler.num_kept());
  spec.hidden_activations.assign(options.hidden_sizes.size(), options.hidden_activation);
  spec.output_activation = options.output_activation;
  spec.shortcut = options.shortcut;
  if (!spec.IsValid(&error)) throw InputError("network: " + error);
  if (options.initial_model) {
    CheckInitialModel(*options.initial_model, options, spec, in_scaler, out_scaler);
  }

  // Checkpoint and resume: one file for all restarts, updated under the mutex.
  const std::string data_hash =
      options.data_hash.empty() ? Fnv1a64Hex(FormatCsv(table)) : options.data_hash;
  TrainingCheckpoint checkpoint;
  checkpoint.fingerprint = TrainingFingerprint(options, data_hash);
  checkpoint.command = options.checkpoint_command;
  if (options.resume) {
    const std::string source =
        options.resume_source.empty() ? std::string("checkpoint") : options.resume_source;
    CheckFingerprint(options.resume->fingerprint, checkpoint.fingerprint, source);
    if (options.resume->restarts.size() != static_cast<std::size_t>(options.restarts)) {
      throw InputError(source + ": the checkpoint holds " +
                       std::to_string(options.resume->restarts.size()) + " restarts, this run has " +
                       std::to_string(options.restarts));
    }
    checkpoint.restarts = options.resume->restarts;
    if (options.checkpoint_command.empty()) checkpoint.command = options.resume->command;
  } else {
    checkpoint.restarts.resize(static_cast<std::size_t>(options.restarts));
  }
  const bool checkpointing = !options.checkpoint_path.empty();

  // Restarts, in parallel; each is deterministic given its seed.
  std::vector<RestartRun> runs(static_cast<std::size_t>(options.restarts));
  std::mutex hook_mutex;
  std::exception_ptr failure;
  auto restart = [&](int k) {
      try {
        RestartRun& run = runs[static_cast<std::size_t>(k)];
        const std::uint64_t seed = options.seed + static_cast<std::uint64_t>(k);
        NetworkObjectiveOptions objective_options;
        objective_options.regularization = options.regularization;
        objective_options.threads = options.training_threads;
        objective_options.start_thread = options.start_thread;
        NetworkObjective objective(spec, x_scaled[0], y_scaled[0], objective_options);
        std::unique_ptr<NetworkObjective> validation, test;
        if (x_scaled[1].cols() > 0) {
          validation = std::make_unique<NetworkObjective>(spec, x_scaled[1], y_scaled[1]);
        }
        if (x_scaled[2].cols() > 0) {
          test = std::make_unique<NetworkObjective>(spec, x_scaled[2], y_scaled[2]);
        }
        Vector x;
        RestartCheckpoint resume_entry;
        {
          std::lock_guard<std::mutex> lock(hook_mutex);
          resume_entry = checkpoint.restarts[static_cast<std::size_t>(k)];
        }
        const bool finished_before = resume_entry.status == RestartStatus::kFinished;
        if (finished_before) {
          if (resume_entry.weights.size() != spec.num_parameters()) {
            throw InputError(options.resume_source + ": checkpoint field 'restarts[" +
                             std::to_string(k) + "].weights' has " +
                             std::to_string(resume_entry.weights.size()) +
                             " values, the network has " + std::to_string(spec.num_parameters()));
          }
        } else if (options.initial_model) {
          x = options.initial_model->weights;  // restart 0 (the only one) starts there
        } else {
          InitializationOptions init;
          init.method = options.initialization;
          init.uniform_range = options.initialization_range;
          init.seed = seed;
          InitializeParameters(spec, init, &x);
        }
        if (!finished_before && options.interrupt != nullptr && options.interrupt->load()) {
          return;  // interrupted before this restart began: it stays as the checkpoint has it
        }
        TrainingHooks hooks;
        if (validation) {
          hooks.validation_cost = [&validation](const Eigen::Ref<const Vector>& w) {
            return Mse(validation.get(), w);
          };
        }
        if (test) {
          hooks.test_cost = [&test](const Eigen::Ref<const Vector>& w) { return Mse(test.get(), w); };
        }
        if (options.on_epoch) {
          hooks.on_epoch = [&options, &hook_mutex, k](const EpochRecord& record) {
            std::lock_guard<std::mutex> lock(hook_mutex);
            return options.on_epoch(k, record);
          };
        }
        hooks.interrupt = options.interrupt;
        if (checkpointing) {
          hooks.checkpoint_every = options.checkpoint_every;
          hooks.on_checkpoint = [&, k](const TrainerState& state) {
            std::lock_guard<std::mutex> lock(hook_mutex);
            RestartCheckpoint& entry = checkpoint.restarts[static_cast<std::size_t>(k)];
            entry.status = RestartStatus::kRunning;
            entry.state = state;
            SaveCheckpoint(options.checkpoint_path, checkpoint);
          };
        }
        if (resume_entry.status == RestartStatus::kRunning) hooks.resume = &resume_entry.state;
        if (finished_before) {
          run.summary = resume_entry.summary;
          x = resume_entry.weights;
        } else if (options.incremental) {
          IncrementalOptions inc = options.incremental_options;
          inc.stopping = options.minimizer.stopping;
          inc.seed = seed;
          run.summary = TrainIncremental(objective, inc, &x, hooks);
        } else {
          MinimizerOptions m = options.minimizer;
          m.rprop.seed = static_cast<unsigned>(seed);
          run.summary = Minimize(objective, m, &x, hooks);
        }
        run.weights = x;
        if (!finished_before && run.summary.stop_reason != StopReason::kInterrupted) {
          std::lock_guard<std::mutex> lock(hook_mutex);
          RestartCheckpoint& entry = checkpoint.restarts[static_cast<std::size_t>(k)];
          entry.status = RestartStatus::kFinished;
          entry.state = TrainerState();
          entry.summary = run.summary;
          entry.weights = x;
          if (checkpointing) SaveCheckpoint(options.checkpoint_path, checkpoint);
        }
        RestartOutcome& o = run.outcome;
        o.seed = seed;
        o.stop_reason = run.summary.stop_reason;
        o.message = run.summary.message;
        o.epochs = run.summary.epochs;
        o.best_epoch = run.summary.best_epoch;
        o.training_time_s = run.summary.training_time_s;
        o.train_perf = x.allFinite() ? Mse(&objective, x) : kNan;
        o.validation_perf = x.allFinite() ? Mse(validation.get(), x) : kNan;
        o.test_perf = x.allFinite() ? Mse(test.get(), x) : kNan;
      } catch (...) {
        std::lock_guard<std::mutex> lock(hook_mutex);
        if (!failure) failure = std::current_exception();
      }
  };
  const int threads = options.threads > 0
                          ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // A thread that cannot be started leaves its restarts to the others (parallel.h).
  const ParallelForReport pool = ParallelFor(options.restarts, threads, restart, options.start_thread);
  report.threads_used = pool.threads_used;
  report.thread_start_failed = pool.start_failed;
  if (failure) std::rethrow_exception(failure);
  for (const RestartRun& run : runs) {
    if (run.summary.stop_reason == StopReason::kInterrupted) report.interrupted = true;
    if (run.summary.stop_reason == StopReason::kNone) ++report.restarts_pending;
  }
  if (report.restarts_pending > 0) report.interrupted = true;
  if (report.interrupted && checkpointing) SaveCheckpoint(options.checkpoint_path, checkpoint);

  // Keep the restart with the lowest validation error (training error without validation set).
  const bool by_validation = report.num_validation > 0;
  int best = -1;
  double best_key = std::numeric_limits<double>::infinity();
  double sum = 0.0, sum_sq = 0.0;
  int counted = 0;
  for (int k = 0; k < options.restarts; ++k) {
    const RestartRun& run = runs[static_cast<std::size_t>(k)];
    report.restarts.push_back(run.outcome);
    if (!IsUsable(run.outcome.stop_reason) || !run.weights.allFinite()) continue;
    const double key = by_validation ? run.outcome.validation_perf : run.outcome.train_perf;
    if (std::isfinite(key) && key < best_key) {
      best_key = key;
      best = k;
    }
    if (std::isfinite(run.outcome.test_perf)) {
      sum += run.outcome.test_perf;
      sum_sq += run.outcome.test_perf * run.outcome.test_perf;
      ++counted;
    }
  }
  report.test_perf_mean = counted > 0 ? sum / counted : kNan;
  report.test_perf_sd =
      counted > 1 ? std::sqrt(std::max(0.0, (sum_sq - sum * sum / counted) / (counted - 1))) : (counted == 1 ? 0.0 : kNan);
  report.training_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (best < 0) {
    report.success = false;
    const RestartRun& first = runs.front();
    report.summary = first.summary;
    report.message = report.interrupted && report.restarts_pending == options.restarts
                         ? std::string("interrupted before any restart trained an epoch")
                         : "training failed in every restart (" +
                               std::string(ToString(first.outcome.stop_reason)) +
                               "): " + first.outcome.message;
    return report;
  }
  const RestartRun& kept = runs[static_cast<std::size_t>(best)];
  report.success = true;
  report.best_restart = best;
  report.summary = kept.summary;
  report.message = kept.summary.message;

  Model& m = report.model;
  m.propsense_version = PROPSENSE_VERSION;
  m.network = spec;
  m.weights = kept.weights;
  m.inputs = ds.inputs;
  for (const auto& in : ds.inputs) m.input_units.push_back(UnitFromColumnName(in.column));
  m.outputs = ds.outputs;
  for (const auto& out : ds.outputs) m.output_units.push_back(UnitFromColumnName(out));
  m.input_scaler = in_scaler.parameters();
  m.output_scaler = out_scaler.parameters();
  m.time_series = options.time_series;
  ModelTrainingInfo& t = m.training;
  t.algorithm = options.AlgorithmName();
  t.stop_reason = report.interrupted ? std::string(ToString(StopReason::kInterrupted))
                                     : std::string(ToString(kept.outcome.stop_reason));
  t.message = kept.outcome.message;
  t.epochs = kept.outcome.epochs;
  t.best_epoch = kept.outcome.best_epoch;
  t.training_time_s = report.training_time_s;
  t.train_perf = kept.outcome.train_perf;
  t.validation_perf = kept.outcome.validation_perf;
  t.test_perf = kept.outcome.test_perf;
  t.seed = options.seed;
  t.restarts = options.restarts;
  t.best_restart = best;
  t.test_perf_mean = report.test_perf_mean;
  t.test_perf_sd = report.test_perf_sd;
  t.division = options.division.ToString();
  t.num_train = report.num_train;
  t.num_validation = report.num_validation;
  t.num_test = report.num_test;
  const auto& rec = kept.summary.record;
  m.record.num_records = static_cast<int>(rec.size());
  if (!rec.empty()) {
    m.record.initial_perf = rec.front().cost;
    m.record.final_perf = rec.back().cost;
    m.record.final_gradient_norm = rec.back().gradient_norm;
  }
  m.record.best_validation_perf = kept.summary.best_validation_cost;
  m.data.source = options.data_source.empty() ? table.source() : options.data_source;
  m.data.fnv1a64 = data_hash;
  m.data.num_rows = table.num_rows();

  // Metrics in the outputs' own units, per split.
  Network network(spec);
  network.set_parameters(kept.weights);
  for (int s = 0; s < 3; ++s) {
    if (sets[s]->empty()) continue;
    Matrix y, y_raw;
    network.Predict(x_scaled[s], &y);
    out_scaler.Reverse(y, &y_raw);
    SplitMetrics sm;
    sm.split = static_cast<Split>(s);
    sm.count = static_cast<Eigen::Index>(sets[s]->size());
    sm.outputs = PerOutputMetrics(y_raw, Dataset::Columns(ds.targets, *sets[s]));
    report.metrics.push_back(std::move(sm));
  }
  return report;
}

Table ReadDataCsv(const std::string& path, const std::vector<std::string>& extra_text_columns,
                  std::string* fnv1a64) {
  const std::string text = ReadFileToString(path);
  CsvReadOptions csv;
  csv.text_columns = {"split", "segment"};
  for (const auto& name : extra_text_columns) csv.text_columns.push_back(name);
  if (fnv1a64 != nullptr) *fnv1a64 = Fnv1a64Hex(text);
  return ParseCsv(text, path, csv);
}

Table TrainingRecordTable(const std::vector<EpochRecord>& record) {
  const std::vector<std::string> names = {"epoch", "time_s", "train_perf", "validation_perf",
                                          "test_perf", "gradient_norm", "step", "mu", "lambda",
                                          "validation_failures"};
  Matrix v(static_cast<Eigen::Index>(record.size()), static_cast<Eigen::Index>(names.size()));
  for (std::size_t k = 0; k < record.size(); ++k) {
    const EpochRecord& r = record[k];
    v.row(static_cast<Eigen::Index>(k)) << r.epoch, r.time_s, r.cost, r.validation_cost,
        r.test_cost, r.gradient_norm, r.step, r.mu, r.lambda, r.validation_failures;
  }
  return Table(names, v);
}

namespace {

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json MetricsJson(const std::vector<std::string>& outputs,
                           const std::vector<RegressionMetrics>& metrics) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t o = 0; o < metrics.size(); ++o) {
    const RegressionMetrics& m = metrics[o];
    j[outputs[o]] = {{"count", m.count},        {"mse", Number(m.mse)},
                     {"rmse", Number(m.rmse)},  {"mae", Number(m.mae)},
                     {"max_error", Number(m.max_error)}, {"r_squared", Number(m.r_squared)},
                     {"slope", Number(m.slope)}, {"intercept", Number(m.intercept)},
                     {"r", Number(m.r)}};
  }
  return j;
}

}  // namespace

std::string TrainReportToJson(const TrainReport& report) {
  nlohmann::json j;
  j["success"] = report.success;
  j["message"] = report.message;
  j["algorithm"] = report.summary.algorithm;
  j["stop_reason"] = report.interrupted ? std::string(ToString(StopReason::kInterrupted))
                                        : std::string(ToString(report.summary.stop_reason));
  j["interrupted"] = report.interrupted;
  j["restarts_pending"] = report.restarts_pending;
  const bool have = !report.restarts.empty();
  const RestartOutcome empty;
  const RestartOutcome& best = have ? report.best() : empty;
  j["epochs"] = report.summary.epochs;
  j["best_epoch"] = report.summary.best_epoch;
  j["training_time_s"] = report.training_time_s;
  j["train_perf"] = Number(best.train_perf);
  j["validation_perf"] = Number(best.validation_perf);
  j["test_perf"] = Number(best.test_perf);
  j["perf_units"] = "mse of scaled targets";
  j["num_train"] = report.num_train;
  j["num_validation"] = report.num_validation;
  j["num_test"] = report.num_test;
  j["removed_inputs"] = report.removed_inputs;
  j["removed_outputs"] = report.removed_outputs;
  j["best_restart"] = report.best_restart;
  j["test_perf_mean"] = Number(report.test_perf_mean);
  j["test_perf_sd"] = Number(report.test_perf_sd);
  nlohmann::json restarts = nlohmann::json::array();
  for (const RestartOutcome& r : report.restarts) {
    restarts.push_back({{"seed", r.seed},
                        {"stop_reason", std::string(ToString(r.stop_reason))},
                        {"epochs", r.epochs},
                        {"best_epoch", r.best_epoch},
                        {"training_time_s", r.training_time_s},
                        {"train_perf", Number(r.train_perf)},
                        {"validation_perf", Number(r.validation_perf)},
                        {"test_perf", Number(r.test_perf)}});
  }
  j["restarts"] = restarts;
  nlohmann::json metrics = nlohmann::json::object();
  for (const SplitMetrics& sm : report.metrics) {
    metrics[std::string(ToString(sm.split))] = MetricsJson(report.model.outputs, sm.outputs);
  }
  j["metrics"] = metrics;
  return j.dump(1);
}

std::string EvaluationReportToJson(const EvaluationReport& report) {
  nlohmann::json j;
  j["rows_used"] = report.rows_used;
  j["rows_without_history"] = report.rows_without_history;
  j["rows_extrapolating"] = report.rows_extrapolating;
  j["metrics"] = MetricsJson(report.outputs, report.metrics);
  if (!report.split_names.empty()) {
    nlohmann::json splits = nlohmann::json::object();
    for (std::size_t s = 0; s < report.split_names.size(); ++s) {
      splits[report.split_names[s]] = MetricsJson(report.outputs, report.split_metrics[s]);
    }
    j["splits"] = splits;
  }
  return j.dump(1);
}

}  // namespace propsense::train
