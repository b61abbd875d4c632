// `propsense train`: trains a soft-sensor network on a CSV file and writes a model file.
// Parses options into train::TrainOptions, calls train::TrainNetwork, prints the summary.
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <type_traits>

#include <signal.h>

#include <nlohmann/json.hpp>

#include "command.h"
#include "propsense/train/atomic_file.h"
#include "propsense/train/checkpoint.h"
#include "propsense/train/csv.h"
#include "propsense/train/error.h"
#include "propsense/train/json_text.h"
#include "propsense/train/metrics.h"
#include "propsense/train/progress.h"
#include "propsense/train/trainer.h"

namespace propsense::app {
namespace {

struct TrainArgs {
  std::string data, inputs, outputs, hidden = "10", algorithm = "lm";
  std::string division = "random:0.7,0.15,0.15", out, record;
  std::string scaling = "mapminmax", hidden_activation = "tansig", output_activation = "purelin";
  std::string initialization = "nguyen-widrow-matlab";
  std::uint64_t seed = 1;
  int restarts = 1, threads = 0, training_threads = 1;
  std::optional<int> epochs, max_fail;
  std::optional<double> goal, min_grad, time_s, learning_rate, momentum;
  double regularization = 0.0;
  bool legacy_2002 = false, matlab_2008 = false, json = false, quiet = false;
  std::string init, checkpoint, resume, stop = "max_fail";
  bool refit_scalers = false;
  int checkpoint_every = 0, strip = 5;
  double min_progress = 0.0;
};

// SIGINT/SIGTERM during a checkpointed training: raise the flag the trainers poll at every
// epoch end, and put the previous handler back so that a second signal ends the process as
// before (with the temporary files removed).
std::atomic<bool> g_interrupt{false};
struct sigaction g_previous_int {}, g_previous_term {};

extern "C" void RaiseInterrupt(int signal_number) {
  g_interrupt.store(true);
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
  (void)signal_number;
}

class InterruptScope {
 public:
  InterruptScope() {
    static_assert(std::atomic<bool>::is_always_lock_free);
    g_interrupt.store(false);
    struct sigaction action {};
    action.sa_handler = RaiseInterrupt;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &g_previous_int);
    ::sigaction(SIGTERM, &action, &g_previous_term);
  }
  ~InterruptScope() {
    ::sigaction(SIGINT, &g_previous_int, nullptr);
    ::sigaction(SIGTERM, &g_previous_term, nullptr);
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

// --stop max_fail | gl:ALPHA | pq:ALPHA | up:S (Prechelt 1998).
void ParseStopRule(const std::string& text, train::StoppingCriteria* stop) {
  const std::string expected =
      "expected max_fail, gl:ALPHA, pq:ALPHA (ALPHA > 0) or up:S (S an integer >= 1)";
  if (text == "max_fail" || text == "maxfail") {
    stop->validation_rule = train::ValidationRule::kMaxFail;
    return;
  }
  const std::size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string value = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  double v = 0.0;
  if (colon == std::string::npos || !train::ParseDouble(value, &v) || !(v > 0.0) ||
      !std::isfinite(v)) {
    throw InputError("--stop '" + text + "': " + expected);
  }
  if (kind == "gl" || kind == "pq") {
    stop->validation_rule = kind == "gl" ? train::ValidationRule::kGeneralizationLoss
                                         : train::ValidationRule::kProgressQuotient;
    stop->rule_alpha = v;
  } else if (kind == "up" && v == std::floor(v) && v <= 1e6) {
    stop->validation_rule = train::ValidationRule::kUpStrips;
    stop->rule_strips = static_cast<int>(v);
  } else {
    throw InputError("--stop '" + text + "': " + expected);
  }
}

// Never a bare nan/inf (metrics.h FormatMetric).
std::string Format(double v) { return train::FormatMetric(v, 4); }

void PrintText(const train::TrainReport& r, const std::string& out) {
  const train::TrainingSummary& s = r.summary;
  if (r.interrupted) {
    std::cout << "interrupted: " << r.restarts_pending << " restart(s) not begun; the model holds "
              << "the best weights so far; resume with --resume and the checkpoint\n";
  }
  std::cout << s.algorithm << ": " << train::ToString(s.stop_reason) << " (" << s.message
            << ") after " << s.epochs << " epochs, best epoch " << s.best_epoch << ", "
            << Format(r.training_time_s) << " s\n";
  std::cout << "samples: " << r.num_train << " train, " << r.num_validation << " validation, "
            << r.num_test << " test\n";
  if (!r.removed_inputs.empty()) {
    std::cout << "constant inputs removed:";
    for (const auto& name : r.removed_inputs) std::cout << " " << name;
    std::cout << "\n";
  }
  const train::RestartOutcome& b = r.best();
  std::cout << "perf (MSE of scaled targets): train " << Format(b.train_perf) << ", validation "
            << Format(b.validation_perf) << ", test " << Format(b.test_perf) << "\n";
  if (r.restarts.size() > 1) {
    std::cout << "restarts: " << r.restarts.size() << ", kept #" << r.best_restart
              << " (lowest validation perf); test perf mean " << Format(r.test_perf_mean)
              << ", sd " << Format(r.test_perf_sd) << "\n";
  }
  for (const auto& split : r.metrics) {
    for (std::size_t o = 0; o < split.outputs.size(); ++o) {
      const auto& m = split.outputs[o];
      std::cout << "  " << train::ToString(split.split) << " " << r.model.outputs[o] << ": RMSE "
                << Format(m.rmse) << ", MAE " << Format(m.mae) << ", max " << Format(m.max_error)
                << ", R2 " << Format(m.r_squared) << ", R " << Format(m.r) << "\n";
    }
  }
  std::cout << "model written to " << out << "\n";
}

// The options a checkpoint records for `--resume FILE` alone (not --json, --quiet, --resume).
nlohmann::json StoredArgs(const TrainArgs& a) {
  auto opt = [](const auto& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"--data", a.data},
          {"--inputs", a.inputs},
          {"--outputs", a.outputs},
          {"--hidden", a.hidden},
          {"--algorithm", a.algorithm},
          {"--division", a.division},
          {"--out", a.out},
          {"--record", a.record},
          {"--scaling", a.scaling},
          {"--hidden-activation", a.hidden_activation},
          {"--initialization", a.initialization},
          {"--output-activation", a.output_activation},
          {"--seed", a.seed},
          {"--restarts", a.restarts},
          {"--threads", a.threads},
          {"--training-threads", a.training_threads},
          {"--epochs", opt(a.epochs)},
          {"--max-fail", opt(a.max_fail)},
          {"--goal", opt(a.goal)},
          {"--min-grad", opt(a.min_grad)},
          {"--time", opt(a.time_s)},
          {"--learning-rate", opt(a.learning_rate)},
          {"--momentum", opt(a.momentum)},
          {"--regularization", a.regularization},
          {"--matlab-legacy-2002", a.legacy_2002},
          {"--matlab-2008", a.matlab_2008},
          {"--init", a.init},
          {"--refit-scalers", a.refit_scalers},
          {"--stop", a.stop},
          {"--strip", a.strip},
          {"--min-progress", a.min_progress},
          {"--checkpoint", a.checkpoint},
          {"--checkpoint-every", a.checkpoint_every}};
}

bool StoredValueMissing(const TrainArgs& a, const std::string& option) {
  const std::string& v = option == "--data"     ? a.data
                         : option == "--inputs" ? a.inputs
                         : option == "--outputs" ? a.outputs
                                                 : a.out;
  return v.empty();
}

// Fills every option this command line does not give from the checkpoint's stored arguments.
// The fingerprint check in TrainNetwork still decides whether the options are the run's.
void MergeStoredArgs(const CLI::App& cmd, const std::string& stored_text, const std::string& source,
                     TrainArgs* a) {
  nlohmann::json stored;
  try {
    stored = nlohmann::json::parse(stored_text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(source + ": checkpoint field 'command' is not the JSON of train's options");
  }
  if (!stored.is_object()) {
    throw InputError(source + ": checkpoint field 'command' is not the JSON of train's options");
  }
  const nlohmann::json now = StoredArgs(*a);
  for (auto it = now.begin(); it != now.end(); ++it) {
    const std::string& option = it.key();
    if (cmd.count(option) > 0 || !stored.contains(option)) continue;
    const nlohmann::json& v = stored[option];
    const auto bad = [&] {
      throw InputError(source + ": checkpoint field 'command." + option + "': unexpected value " +
                       v.dump());
    };
    try {
      // Integers only when they fit their type (json_text.h), never narrowed.
      auto value_of = [&](auto* type_tag) {
        using T = std::remove_pointer_t<decltype(type_tag)>;
        if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
          const std::optional<T> n = json_text::IntegerAs<T>(v);
          if (!n) bad();
          return *n;
        } else {
          return v.get<T>();
        }
      };
      auto set = [&](auto& field) {
        using T = std::decay_t<decltype(field)>;
        field = value_of(static_cast<T*>(nullptr));
      };
      auto set_optional = [&](auto& field) {
        using T = typename std::decay_t<decltype(field)>::value_type;
        if (v.is_null()) {
          field.reset();
        } else {
          field = value_of(static_cast<T*>(nullptr));
        }
      };
      if (option == "--data") set(a->data);
      else if (option == "--inputs") set(a->inputs);
      else if (option == "--outputs") set(a->outputs);
      else if (option == "--hidden") set(a->hidden);
      else if (option == "--algorithm") set(a->algorithm);
      else if (option == "--division") set(a->division);
      else if (option == "--out") set(a->out);
      else if (option == "--record") set(a->record);
      else if (option == "--scaling") set(a->scaling);
      else if (option == "--hidden-activation") set(a->hidden_activation);
      else if (option == "--initialization") set(a->initialization);
      else if (option == "--output-activation") set(a->output_activation);
      else if (option == "--seed") set(a->seed);
      else if (option == "--restarts") set(a->restarts);
      else if (option == "--threads") set(a->threads);
      else if (option == "--training-threads") set(a->training_threads);
      else if (option == "--epochs") set_optional(a->epochs);
      else if (option == "--max-fail") set_optional(a->max_fail);
      else if (option == "--goal") set_optional(a->goal);
      else if (option == "--min-grad") set_optional(a->min_grad);
      else if (option == "--time") set_optional(a->time_s);
      else if (option == "--learning-rate") set_optional(a->learning_rate);
      else if (option == "--momentum") set_optional(a->momentum);
      else if (option == "--regularization") set(a->regularization);
      else if (option == "--matlab-legacy-2002") set(a->legacy_2002);
      else if (option == "--matlab-2008") set(a->matlab_2008);
      else if (option == "--init") set(a->init);
      else if (option == "--refit-scalers") set(a->refit_scalers);
      else if (option == "--stop") set(a->stop);
      else if (option == "--strip") set(a->strip);
      else if (option == "--min-progress") set(a->min_progress);
      else if (option == "--checkpoint") set(a->checkpoint);
      else if (option == "--checkpoint-every") set(a->checkpoint_every);
    } catch (const nlohmann::json::exception&) {
      bad();
    }
  }
}

CommandRun SetupTrain(CLI::App& parent) {
  auto* cmd = parent.add_subcommand("train", "Train a network soft sensor on a CSV file");
  auto a = std::make_shared<TrainArgs>();
  // --data, --inputs, --outputs and --out are required unless --resume gives them.
  cmd->add_option("--data", a->data, "CSV file with input and output columns (required)");
  cmd->add_option("--inputs", a->inputs,
                  "input columns, comma-separated; delays in samples after @: a,b@0,5,10 (required)");
  cmd->add_option("--outputs", a->outputs, "output columns, comma-separated (required)");
  cmd->add_option("--hidden", a->hidden, "hidden layer sizes, e.g. 10 or 10,5; 0 = linear model")
      ->capture_default_str();
  cmd->add_option("--algorithm", a->algorithm,
                  "scg|lm|br|cgf|cgp|cgb|oss|bfgs|lbfgs|rprop|gdx|gda|gdm|gd|incremental")
      ->capture_default_str();
  cmd->add_option("--division", a->division,
                  "random:T,V,S | block:T,V,S | interleaved:T,V,S | column:NAME | "
                  "index:TRAIN_FILE,VALIDATION_FILE,TEST_FILE | all")
      ->capture_default_str();
  AddInteger(cmd, "--seed", a->seed, "seed of the division and restart 0", std::uint64_t{0},
             std::numeric_limits<std::uint64_t>::max())
      ->capture_default_str();
  AddInteger(cmd, "--restarts", a->restarts, "independent restarts (seeds seed..seed+K-1)", 1,
             train::TrainOptions::kMaxRestarts)
      ->capture_default_str();
  AddInteger(cmd, "--threads", a->threads, "threads for the restarts (0: one per core)", 0,
             train::TrainOptions::kMaxThreads)
      ->capture_default_str();
  AddInteger(cmd, "--training-threads", a->training_threads,
             "threads inside one training's evaluations (0: one per core; results are "
             "bit-identical for a given count)",
             0, train::TrainOptions::kMaxThreads)
      ->capture_default_str();
  AddInteger(cmd, "--epochs", a->epochs, "maximum epochs (default 1000)", 0,
             std::numeric_limits<int>::max());
  cmd->add_option("--goal", a->goal, "performance goal (default 0)");
  cmd->add_option("--min-grad", a->min_grad, "minimum gradient norm (default per algorithm)");
  AddInteger(cmd, "--max-fail", a->max_fail, "validation failures before stopping; 0 disables", 0,
             std::numeric_limits<int>::max());
  cmd->add_option("--time", a->time_s, "maximum training time per restart in seconds");
  cmd->add_option("--learning-rate", a->learning_rate, "gd/gdm/gdx/incremental learning rate");
  cmd->add_option("--momentum", a->momentum, "gdm/gdx/incremental momentum");
  cmd->add_option("--regularization", a->regularization, "MATLAB performParam.regularization")
      ->capture_default_str();
  cmd->add_option("--scaling", a->scaling, "mapminmax|mapstd|none (inputs and outputs)")
      ->capture_default_str();
  cmd->add_option("--hidden-activation", a->hidden_activation, "tansig|logsig|purelin|relu|elliott")
      ->capture_default_str();
  cmd->add_option("--output-activation", a->output_activation, "purelin|tansig|logsig|...")
      ->capture_default_str();
  cmd->add_option("--initialization", a->initialization,
                  "nguyen-widrow-matlab (MATLAB's initnw, alias initnw) | nguyen-widrow (the 1990 "
                  "paper's, alias nw) | glorot | uniform")
      ->capture_default_str();
  cmd->add_flag("--matlab-legacy-2002", a->legacy_2002,
                "MATLAB NNT 4 (2002): for cgf/cgp/cgb epochs 100, max_fail 5, min_grad 1e-6 and NNT 4's "
                "srchcha; lm/br with the plain-sum step and gamma from the epoch's start");
  cmd->add_flag("--matlab-2008", a->matlab_2008,
                "MATLAB 2008 (NNT 6): lm/br with the plain-sum step and gamma from the epoch's start, "
                "the rest as R2012b (the default)");
  cmd->add_option("--stop", a->stop,
                  "validation stop rule: max_fail (MATLAB), or Prechelt's gl:ALPHA, pq:ALPHA, up:S")
      ->capture_default_str();
  AddInteger(cmd, "--strip", a->strip, "epochs per training strip for gl/pq/up and --min-progress", 1,
             1000000)
      ->capture_default_str();
  cmd->add_option("--min-progress", a->min_progress,
                  "stop when Prechelt's training progress P_strip falls below this (0: off)")
      ->capture_default_str();
  cmd->add_option("--init", a->init, "start from this model's weights (and scalers)");
  cmd->add_flag("--refit-scalers", a->refit_scalers, "with --init: fit the scalers on --data");
  cmd->add_option("--checkpoint", a->checkpoint,
                  "checkpoint file: the whole training state, written atomically; SIGINT/SIGTERM "
                  "stop the run cleanly and write it");
  AddInteger(cmd, "--checkpoint-every", a->checkpoint_every,
             "epochs between checkpoints (0: only on SIGINT/SIGTERM)", 0,
             std::numeric_limits<int>::max())
      ->capture_default_str();
  cmd->add_option("--resume", a->resume,
                  "continue the run of this checkpoint; options not given are the checkpointed "
                  "run's, options given must equal them");
  cmd->add_option("--out", a->out, "model file to write (JSON) (required)");
  cmd->add_option("--record", a->record, "per-epoch training record CSV to write");
  cmd->add_flag("--json", a->json, "print one JSON summary object");
  cmd->add_flag("--quiet", a->quiet, "no progress line");

  return [a, cmd]() -> int {
    // --resume FILE: the options of the checkpointed run, where this command line gives none.
    std::optional<train::TrainingCheckpoint> resumed;
    if (!a->resume.empty()) {
      resumed = train::LoadCheckpoint(a->resume);
      if (!resumed->command.empty()) MergeStoredArgs(*cmd, resumed->command, a->resume, a.get());
    }
    for (const char* option : {"--data", "--inputs", "--outputs", "--out"}) {
      if (cmd->count(option) == 0 && StoredValueMissing(*a, option)) {
        throw InputError(std::string(option) + " is required (or --resume with a checkpoint that "
                         "records it)");
      }
    }
    train::TrainOptions o;
    std::string hash;
    const train::DivisionSpec division = train::ParseDivision(a->division);
    // Before any work: no output may overwrite an input or another output, and both folders
    // must exist (a bad --record is found before the model is touched).
    std::vector<NamedPath> inputs = {{"--data", a->data}, {"--init", a->init}};
    for (const std::string* index : {&division.train_file, &division.validation_file, &division.test_file}) {
      inputs.push_back({"--division", *index});
    }
    // The checkpoint may be the file resumed from (a resumed run goes on checkpointing there).
    CheckOutputPaths(inputs, {{"--out", a->out}, {"--record", a->record}, {"--checkpoint", a->checkpoint}});
    inputs.push_back({"--resume", a->resume});
    CheckOutputPaths(inputs, {{"--out", a->out}, {"--record", a->record}});
    if (a->checkpoint_every > 0 && a->checkpoint.empty()) {
      throw InputError("--checkpoint-every " + std::to_string(a->checkpoint_every) +
                       " needs --checkpoint FILE");
    }
    if (a->refit_scalers && a->init.empty()) throw InputError("--refit-scalers needs --init MODEL");
    std::vector<std::string> text_columns;
    if (division.method == train::DivisionMethod::kColumn) text_columns.push_back(division.column);
    const train::Table table = train::ReadDataCsv(a->data, text_columns, &hash);
    o.data_source = a->data;
    o.data_hash = hash;
    o.inputs = train::ParseInputList(a->inputs);
    o.outputs = train::ParseNameList(a->outputs, "outputs");
    o.hidden_sizes = train::ParseHiddenSizes(a->hidden);
    o.division = division;
    o.seed = a->seed;
    o.restarts = a->restarts;
    o.threads = a->threads;
    o.training_threads = a->training_threads;
    o.regularization = a->regularization;
    const auto scaling = train::ScalingMethodFromString(a->scaling);
    if (!scaling) throw InputError("--scaling '" + a->scaling + "': expected mapminmax, mapstd or none");
    o.input_scaling.method = o.output_scaling.method = *scaling;
    const auto hidden_act = train::ActivationFromString(a->hidden_activation);
    if (!hidden_act) throw InputError("--hidden-activation '" + a->hidden_activation + "': unknown");
    o.hidden_activation = *hidden_act;
    const auto output_act = train::ActivationFromString(a->output_activation);
    if (!output_act) throw InputError("--output-activation '" + a->output_activation + "': unknown");
    o.output_activation = *output_act;
    const auto initialization = train::InitializationFromString(a->initialization);
    if (!initialization) {
      throw InputError("--initialization '" + a->initialization +
                       "': expected nguyen-widrow-matlab (initnw), nguyen-widrow (nw), glorot or "
                       "uniform");
    }
    o.initialization = *initialization;
    if (a->algorithm == "incremental") {
      o.incremental = true;
    } else {
      const auto algorithm = train::AlgorithmFromString(a->algorithm);
      if (!algorithm) {
        throw InputError("--algorithm '" + a->algorithm +
                         "': expected scg, lm, br, cgf, cgp, cgb, oss, bfgs, lbfgs, rprop, gdx, gda, "
                         "gdm, gd or incremental");
      }
      o.minimizer.algorithm = *algorithm;
    }
    if (a->legacy_2002 && a->matlab_2008) {
      throw InputError("--matlab-legacy-2002 and --matlab-2008: choose one MATLAB release");
    }
    if (a->legacy_2002) o.ApplyMatlabLegacy2002();
    if (a->matlab_2008) o.ApplyMatlab2008();
    train::StoppingCriteria& stop = o.minimizer.stopping;
    if (a->epochs) stop.max_epochs = *a->epochs;
    if (a->goal) stop.goal = *a->goal;
    if (a->min_grad) stop.min_gradient = *a->min_grad;
    if (a->max_fail) stop.max_fail = *a->max_fail;
    if (a->time_s) stop.max_time_s = *a->time_s;
    if (a->learning_rate) {
      o.minimizer.gradient_descent.learning_rate = *a->learning_rate;
      o.incremental_options.learning_rate = *a->learning_rate;
    }
    if (a->momentum) {
      o.minimizer.gradient_descent.momentum = *a->momentum;
      o.incremental_options.momentum = *a->momentum;
    }
    ParseStopRule(a->stop, &stop);
    stop.strip_length = a->strip;
    if (!(a->min_progress >= 0.0) || !std::isfinite(a->min_progress)) {
      throw InputError("--min-progress must be finite and >= 0");
    }
    stop.min_training_progress = a->min_progress;
    if (!a->init.empty()) {
      o.initial_model = train::LoadModel(a->init);
      o.refit_scalers = a->refit_scalers;
    }
    if (resumed) {
      o.resume = std::move(resumed);
      o.resume_source = a->resume;
    }
    o.checkpoint_command = StoredArgs(*a).dump();
    o.checkpoint_path = a->checkpoint;
    o.checkpoint_every = a->checkpoint_every;
    std::unique_ptr<InterruptScope> interrupt_scope;
    if (!a->checkpoint.empty()) {
      interrupt_scope = std::make_unique<InterruptScope>();
      o.interrupt = &g_interrupt;
    }
    train::ProgressLine progress(&std::cerr, ShowProgress(a->quiet || a->json), stop.max_epochs,
                                 o.restarts);
    if (progress.enabled()) {
      o.on_epoch = [&progress](int restart, const train::EpochRecord& r) {
        return progress.Update(restart, r);
      };
    }
    const train::TrainReport report = train::TrainNetwork(table, o);
    interrupt_scope.reset();  // from here a signal ends the process as for every command
    progress.Finish();
    if (!report.success) {
      if (a->json) {
        std::cout << train::TrainReportToJson(report) << "\n";
      }
      std::cerr << "propsense train: failed: " << report.message << "; no model written\n";
      return kExitRunFailed;
    }
    if (report.thread_start_failed) {
      std::cerr << "propsense train: note: fewer threads could be started than asked; the restarts ran on "
                << report.threads_used << "\n";
    }
    // The model and the record as one set: both written to temporaries (the model validated by
    // its loader), then renamed; on any error neither target is touched.
    OutputFiles outputs;
    outputs.Stage(a->out, train::ModelFileText(a->out, report.model));
    if (!a->record.empty()) {
      const train::Table record = train::TrainingRecordTable(report.summary.record);
      const std::string record_text = train::FormatCsv(record);
      // Read back as `csv check` would (the record holds nan for epochs without validation):
      // nothing is written that our own reader rejects.
      train::CsvReadOptions read_back;
      read_back.allow_non_finite = true;
      const train::Table reread = train::ParseCsv(record_text, a->record, read_back);
      if (reread.num_rows() != record.num_rows() || reread.column_names() != record.column_names()) {
        throw propsense::RunError("the training record for '" + a->record +
                       "' does not read back as written; nothing was written");
      }
      outputs.Stage(a->record, record_text);
    }
    outputs.Commit();
    if (a->json) {
      std::cout << train::TrainReportToJson(report) << "\n";
    } else {
      PrintText(report, a->out);
    }
    if (report.interrupted) {
      // Exit 1 so that a script does not take the model of an unfinished run for the result.
      std::cerr << "propsense train: interrupted; checkpoint written to " << a->checkpoint
                << "; continue with --resume " << a->checkpoint << "\n";
      return kExitRunFailed;
    }
    return kExitOk;
  };
}

}  // namespace
PROPSENSE_REGISTER_COMMAND("train", SetupTrain);
}  // namespace propsense::app
