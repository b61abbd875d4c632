#include "propsense/train/checkpoint.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <nlohmann/json.hpp>

#include "propsense/train/atomic_file.h"
#include "propsense/train/error.h"
#include "propsense/train/json_text.h"

namespace propsense::train {
namespace {

using json = nlohmann::json;

constexpr std::string_view kFormatName = "propsense-training-checkpoint";
// Generous bounds that no real run reaches; a hostile file cannot ask for more.
constexpr std::int64_t kMaxEpochs = std::numeric_limits<int>::max();
constexpr std::int64_t kMaxMatrixSide = 1 << 20;

constexpr std::string_view kStopReasons[] = {
    "none",        "max_epochs", "goal",           "min_gradient",    "max_fail",
    "max_time",    "mu_max",     "min_step",       "user_request",    "non_finite_cost",
    "invalid_options", "early_stopping", "min_progress", "interrupted"};
constexpr StopReason kStopReasonValues[] = {
    StopReason::kNone,          StopReason::kMaxEpochs,      StopReason::kGoal,
    StopReason::kMinGradient,   StopReason::kMaxFail,        StopReason::kMaxTime,
    StopReason::kMuMax,         StopReason::kMinStep,        StopReason::kUserRequest,
    StopReason::kNonFiniteCost, StopReason::kInvalidOptions, StopReason::kEarlyStopping,
    StopReason::kMinProgress,   StopReason::kInterrupted};

json Exact(double v) { return FormatExactDouble(v); }

json ExactVector(const Eigen::Ref<const Vector>& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(FormatExactDouble(v[i]));
  return a;
}

json ExactMatrix(const Matrix& m) {
  json a = json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(FormatExactDouble(m(r, c)));
  }
  return {{"rows", m.rows()}, {"cols", m.cols()}, {"column_major", a}};
}

json RecordJson(const std::vector<EpochRecord>& record) {
  // One array per epoch: epoch, time_s, cost, validation_cost, test_cost, gradient_norm, step,
  // mu, lambda, effective_parameters, sum_squared_weights, validation_failures.
  json a = json::array();
  for (const EpochRecord& r : record) {
    a.push_back({r.epoch, Exact(r.time_s), Exact(r.cost), Exact(r.validation_cost),
                 Exact(r.test_cost), Exact(r.gradient_norm), Exact(r.step), Exact(r.mu),
                 Exact(r.lambda), Exact(r.effective_parameters), Exact(r.sum_squared_weights),
                 r.validation_failures});
  }
  return a;
}

json StateJson(const TrainerState& s) {
  json j;
  j["algorithm"] = s.algorithm;
  j["epoch"] = s.epoch;
  j["validation_failures"] = s.validation_failures;
  j["best_validation_cost"] = Exact(s.best_validation_cost);
  j["best_record"] = s.best_record;
  j["x"] = ExactVector(s.x);
  j["best_x"] = ExactVector(s.best_x);
  j["elapsed_s"] = Exact(s.elapsed_s);
  j["initial_cost"] = Exact(s.initial_cost);
  j["num_cost_evaluations"] = s.num_cost_evaluations;
  j["num_gradient_evaluations"] = s.num_gradient_evaluations;
  j["consecutive_non_finite"] = s.consecutive_non_finite;
  j["rising_strips"] = s.rising_strips;
  j["last_strip_validation_cost"] = Exact(s.last_strip_validation_cost);
  j["record"] = RecordJson(s.record);
  json scalars = json::object(), vectors = json::object(), matrices = json::object(),
       integers = json::object(), texts = json::object();
  for (const auto& [name, v] : s.scalars) scalars[name] = Exact(v);
  for (const auto& [name, v] : s.vectors) vectors[name] = ExactVector(v);
  for (const auto& [name, m] : s.matrices) matrices[name] = ExactMatrix(m);
  for (const auto& [name, v] : s.integers) integers[name] = v;
  for (const auto& [name, t] : s.texts) texts[name] = t;
  j["scalars"] = scalars;
  j["vectors"] = vectors;
  j["matrices"] = matrices;
  j["integers"] = integers;
  j["texts"] = texts;
  return j;
}

json SummaryJson(const TrainingSummary& s) {
  json j;
  j["stop_reason"] = std::string(ToString(s.stop_reason));
  j["message"] = s.message;
  j["algorithm"] = s.algorithm;
  j["epochs"] = s.epochs;
  j["best_epoch"] = s.best_epoch;
  j["training_time_s"] = Exact(s.training_time_s);
  j["initial_cost"] = Exact(s.initial_cost);
  j["final_cost"] = Exact(s.final_cost);
  j["best_validation_cost"] = Exact(s.best_validation_cost);
  j["test_cost_at_best"] = Exact(s.test_cost_at_best);
  j["num_cost_evaluations"] = s.num_cost_evaluations;
  j["num_gradient_evaluations"] = s.num_gradient_evaluations;
  j["effective_parameters"] = Exact(s.effective_parameters);
  j["sum_squared_weights"] = Exact(s.sum_squared_weights);
  j["record"] = RecordJson(s.record);
  return j;
}

// Field access with the key path in every message.
class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw InputError(source_ + ": checkpoint field '" + path + "': " + what);
  }

  const json& Field(const json& object, const std::string& path, const std::string& key) const {
    if (!object.is_object()) Fail(path, "expected an object");
    const auto it = object.find(key);
    if (it == object.end()) Fail(Join(path, key), "missing");
    return *it;
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double Double(const json& j, const std::string& path) const {
    double v = 0.0;
    if (!j.is_string() || !ParseExactDouble(j.get<std::string>(), &v)) {
      Fail(path, "expected a number as exact text (hex float, nan, inf), got " + j.dump());
    }
    return v;
  }
  double FiniteDouble(const json& j, const std::string& path) const {
    const double v = Double(j, path);
    if (!std::isfinite(v)) Fail(path, "must be finite, got " + j.dump());
    return v;
  }
  std::int64_t Integer(const json& j, const std::string& path, std::int64_t lo,
                       std::int64_t hi) const {
    const auto v = json_text::IntegerAs<std::int64_t>(j);
    if (!v || *v < lo || *v > hi) {
      Fail(path, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "], got " + j.dump());
    }
    return *v;
  }
  int Int(const json& j, const std::string& path, std::int64_t lo = 0,
          std::int64_t hi = kMaxEpochs) const {
    return static_cast<int>(Integer(j, path, lo, hi));
  }
  std::string String(const json& j, const std::string& path) const {
    if (!j.is_string()) Fail(path, "expected a string, got " + j.dump());
    return j.get<std::string>();
  }
  const json& Array(const json& j, const std::string& path) const {
    if (!j.is_array()) Fail(path, "expected an array");
    return j;
  }
  Vector Vec(const json& j, const std::string& path, bool finite) const {
    Array(j, path);
    Vector v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string at = path + "[" + std::to_string(i) + "]";
      v[static_cast<Eigen::Index>(i)] = finite ? FiniteDouble(j[i], at) : Double(j[i], at);
    }
    return v;
  }
  Matrix Mat(const json& j, const std::string& path) const {
    const auto rows = Integer(Field(j, path, "rows"), Join(path, "rows"), 0, kMaxMatrixSide);
    const auto cols = Integer(Field(j, path, "cols"), Join(path, "cols"), 0, kMaxMatrixSide);
    const json& values = Array(Field(j, path, "column_major"), Join(path, "column_major"));
    if (values.size() != static_cast<std::size_t>(rows * cols)) {
      Fail(Join(path, "column_major"), "has " + std::to_string(values.size()) +
                                           " values, expected rows x cols = " +
                                           std::to_string(rows * cols));
    }
    const Vector v = Vec(values, Join(path, "column_major"), true);
    return Eigen::Map<const Matrix>(v.data(), rows, cols);
  }

  std::vector<EpochRecord> Records(const json& j, const std::string& path) const {
    Array(j, path);
    std::vector<EpochRecord> out;
    out.reserve(j.size());
    for (std::size_t k = 0; k < j.size(); ++k) {
      const std::string at = path + "[" + std::to_string(k) + "]";
      const json& a = Array(j[k], at);
      if (a.size() != 12) Fail(at, "expected 12 values, got " + std::to_string(a.size()));
      auto item = [&](std::size_t i) -> const json& { return a[i]; };
      auto name = [&](std::size_t i) { return at + "[" + std::to_string(i) + "]"; };
      EpochRecord r;
      r.epoch = Int(item(0), name(0));
      r.time_s = Double(item(1), name(1));
      r.cost = Double(item(2), name(2));
      r.validation_cost = Double(item(3), name(3));
      r.test_cost = Double(item(4), name(4));
      r.gradient_norm = Double(item(5), name(5));
      r.step = Double(item(6), name(6));
      r.mu = Double(item(7), name(7));
      r.lambda = Double(item(8), name(8));
      r.effective_parameters = Double(item(9), name(9));
      r.sum_squared_weights = Double(item(10), name(10));
      r.validation_failures = Int(item(11), name(11));
      out.push_back(r);
    }
    return out;
  }

  TrainerState State(const json& j, const std::string& path) const {
    auto f = [&](const char* key) -> const json& { return Field(j, path, key); };
    auto p = [&](const char* key) { return Join(path, key); };
    TrainerState s;
    s.algorithm = String(f("algorithm"), p("algorithm"));
    s.epoch = Int(f("epoch"), p("epoch"), 1);
    s.validation_failures = Int(f("validation_failures"), p("validation_failures"));
    s.best_validation_cost = Double(f("best_validation_cost"), p("best_validation_cost"));
    s.best_record = Int(f("best_record"), p("best_record"), 0, s.epoch);
    s.x = Vec(f("x"), p("x"), true);
    s.best_x = Vec(f("best_x"), p("best_x"), true);
    if (s.best_x.size() != s.x.size()) {
      Fail(p("best_x"), "has " + std::to_string(s.best_x.size()) + " values, 'x' has " +
                            std::to_string(s.x.size()));
    }
    s.elapsed_s = FiniteDouble(f("elapsed_s"), p("elapsed_s"));
    if (s.elapsed_s < 0.0) Fail(p("elapsed_s"), "must be >= 0");
    s.initial_cost = Double(f("initial_cost"), p("initial_cost"));
    s.num_cost_evaluations = Int(f("num_cost_evaluations"), p("num_cost_evaluations"));
    s.num_gradient_evaluations = Int(f("num_gradient_evaluations"), p("num_gradient_evaluations"));
    s.consecutive_non_finite = Int(f("consecutive_non_finite"), p("consecutive_non_finite"), 0, 9);
    s.rising_strips = Int(f("rising_strips"), p("rising_strips"));
    s.last_strip_validation_cost =
        Double(f("last_strip_validation_cost"), p("last_strip_validation_cost"));
    s.record = Records(f("record"), p("record"));
    if (s.record.size() != static_cast<std::size_t>(s.epoch) + 1) {
      Fail(p("record"), "has " + std::to_string(s.record.size()) + " epochs, expected epoch + 1 = " +
                            std::to_string(s.epoch + 1));
    }
    const auto each = [&](const char* key, auto&& read) {
      const json& object = f(key);
      if (!object.is_object()) Fail(p(key), "expected an object");
      for (auto it = object.begin(); it != object.end(); ++it) read(it.key(), it.value(), p(key) + "." + it.key());
    };
    // The algorithm's values are all finite in a running trainer.
    each("scalars", [&](const std::string& k, const json& v, const std::string& at) {
      s.scalars[k] = FiniteDouble(v, at);
    });
    each("vectors", [&](const std::string& k, const json& v, const std::string& at) {
      s.vectors[k] = Vec(v, at, true);
    });
    each("matrices", [&](const std::string& k, const json& v, const std::string& at) {
      s.matrices[k] = Mat(v, at);
    });
    each("integers", [&](const std::string& k, const json& v, const std::string& at) {
      Array(v, at);
      std::vector<std::int64_t> values;
      for (std::size_t i = 0; i < v.size(); ++i) {
        values.push_back(Integer(v[i], at + "[" + std::to_string(i) + "]",
                                 std::numeric_limits<std::int64_t>::min(),
                                 std::numeric_limits<std::int64_t>::max()));
      }
      s.integers[k] = std::move(values);
    });
    each("texts", [&](const std::string& k, const json& v, const std::string& at) {
      s.texts[k] = String(v, at);
    });
    return s;
  }

  TrainingSummary Summary(const json& j, const std::string& path) const {
    auto f = [&](const char* key) -> const json& { return Field(j, path, key); };
    auto p = [&](const char* key) { return Join(path, key); };
    TrainingSummary s;
    const std::string reason = String(f("stop_reason"), p("stop_reason"));
    bool known = false;
    for (std::size_t i = 0; i < std::size(kStopReasons); ++i) {
      if (reason == kStopReasons[i]) {
        s.stop_reason = kStopReasonValues[i];
        known = true;
      }
    }
    if (!known || s.stop_reason == StopReason::kNone || s.stop_reason == StopReason::kInterrupted) {
      Fail(p("stop_reason"), "'" + reason + "' is not the stop reason of a finished run");
    }
    s.message = String(f("message"), p("message"));
    s.algorithm = String(f("algorithm"), p("algorithm"));
    s.epochs = Int(f("epochs"), p("epochs"));
    s.best_epoch = Int(f("best_epoch"), p("best_epoch"), 0, s.epochs);
    s.training_time_s = Double(f("training_time_s"), p("training_time_s"));
    s.initial_cost = Double(f("initial_cost"), p("initial_cost"));
    s.final_cost = Double(f("final_cost"), p("final_cost"));
    s.best_validation_cost = Double(f("best_validation_cost"), p("best_validation_cost"));
    s.test_cost_at_best = Double(f("test_cost_at_best"), p("test_cost_at_best"));
    s.num_cost_evaluations = Int(f("num_cost_evaluations"), p("num_cost_evaluations"));
    s.num_gradient_evaluations = Int(f("num_gradient_evaluations"), p("num_gradient_evaluations"));
    s.effective_parameters = Double(f("effective_parameters"), p("effective_parameters"));
    s.sum_squared_weights = Double(f("sum_squared_weights"), p("sum_squared_weights"));
    s.record = Records(f("record"), p("record"));
    return s;
  }

 private:
  const std::string& source_;
};

}  // namespace

std::string FormatExactDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[40];
  std::snprintf(text, sizeof text, "%a", v);  // C99 hex float: every bit of the value
  return text;
}

bool ParseExactDouble(std::string_view text, double* v) {
  if (text == "nan") {
    *v = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (text == "inf" || text == "-inf") {
    *v = text[0] == '-' ? -std::numeric_limits<double>::infinity()
                        : std::numeric_limits<double>::infinity();
    return true;
  }
  if (text.empty() || text.size() > 64) return false;
  // Only number characters: strtod alone would also take "nan(...)", "infinity", spaces.
  for (const char c : text) {
    const bool ok = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F') ||
                    c == 'x' || c == 'X' || c == 'p' || c == 'P' || c == '.' || c == '+' ||
                    c == '-';
    if (!ok) return false;
  }
  const std::string copy(text);
  char* end = nullptr;
  errno = 0;
  const double parsed = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size() || errno == ERANGE || !std::isfinite(parsed)) return false;
  *v = parsed;
  return true;
}

std::string_view ToString(RestartStatus status) {
  switch (status) {
    case RestartStatus::kPending: return "pending";
    case RestartStatus::kRunning: return "running";
    case RestartStatus::kFinished: return "finished";
  }
  return "pending";
}

std::string CheckpointToJson(const TrainingCheckpoint& checkpoint) {
  json j;
  j["format"] = std::string(kFormatName);
  j["format_version"] = kCheckpointFormatVersion;
  json fingerprint = json::array();
  for (const auto& [name, value] : checkpoint.fingerprint) fingerprint.push_back({name, value});
  j["fingerprint"] = fingerprint;
  j["command"] = checkpoint.command;
  json restarts = json::array();
  for (const RestartCheckpoint& r : checkpoint.restarts) {
    json e;
    e["status"] = std::string(ToString(r.status));
    if (r.status == RestartStatus::kRunning) e["state"] = StateJson(r.state);
    if (r.status == RestartStatus::kFinished) {
      e["summary"] = SummaryJson(r.summary);
      e["weights"] = ExactVector(r.weights);
    }
    restarts.push_back(e);
  }
  j["restarts"] = restarts;
  return j.dump() + "\n";
}

TrainingCheckpoint CheckpointFromJson(std::string_view text, const std::string& source) {
  const json root = json_text::Parse(text, source);
  const Reader in(source);
  if (!root.is_object()) in.Fail("", "expected a JSON object");
  if (in.String(in.Field(root, "", "format"), "format") != kFormatName) {
    in.Fail("format", "expected \"" + std::string(kFormatName) + "\" (not a propsense checkpoint)");
  }
  in.Integer(in.Field(root, "", "format_version"), "format_version", kCheckpointFormatVersion,
             kCheckpointFormatVersion);
  TrainingCheckpoint checkpoint;
  const json& fingerprint = in.Array(in.Field(root, "", "fingerprint"), "fingerprint");
  for (std::size_t i = 0; i < fingerprint.size(); ++i) {
    const std::string at = "fingerprint[" + std::to_string(i) + "]";
    const json& pair = in.Array(fingerprint[i], at);
    if (pair.size() != 2) in.Fail(at, "expected [name, value]");
    checkpoint.fingerprint.emplace_back(in.String(pair[0], at + "[0]"), in.String(pair[1], at + "[1]"));
  }
  checkpoint.command = in.String(in.Field(root, "", "command"), "command");
  const json& restarts = in.Array(in.Field(root, "", "restarts"), "restarts");
  if (restarts.empty()) in.Fail("restarts", "must hold at least one restart");
  for (std::size_t k = 0; k < restarts.size(); ++k) {
    const std::string at = "restarts[" + std::to_string(k) + "]";
    RestartCheckpoint r;
    const std::string status = in.String(in.Field(restarts[k], at, "status"), at + ".status");
    if (status == "pending") {
      r.status = RestartStatus::kPending;
    } else if (status == "running") {
      r.status = RestartStatus::kRunning;
      r.state = in.State(in.Field(restarts[k], at, "state"), at + ".state");
    } else if (status == "finished") {
      r.status = RestartStatus::kFinished;
      r.summary = in.Summary(in.Field(restarts[k], at, "summary"), at + ".summary");
      r.weights = in.Vec(in.Field(restarts[k], at, "weights"), at + ".weights", true);
    } else {
      in.Fail(at + ".status", "'" + status + "', expected pending, running or finished");
    }
    checkpoint.restarts.push_back(std::move(r));
  }
  return checkpoint;
}

void SaveCheckpoint(const std::string& path, const TrainingCheckpoint& checkpoint) {
  WriteFileAtomically(path, CheckpointToJson(checkpoint));
}

TrainingCheckpoint LoadCheckpoint(const std::string& path) {
  return CheckpointFromJson(ReadFileToString(path), path);
}

void CheckFingerprint(const Fingerprint& in_checkpoint, const Fingerprint& this_run,
                      const std::string& source) {
  for (const auto& [name, value] : this_run) {
    const std::string* found = nullptr;
    for (const auto& entry : in_checkpoint) {
      if (entry.first == name) found = &entry.second;
    }
    if (found == nullptr) {
      throw InputError(source + ": the checkpoint does not record option '" + name +
                       "' (written by another version?); this run has " + name + " = " + value);
    }
    if (*found != value) {
      throw InputError(source + ": the checkpoint was written with " + name + " = " + *found +
                       ", this run has " + name + " = " + value +
                       " (a resume needs the options of the interrupted run)");
    }
  }
  if (in_checkpoint.size() != this_run.size()) {
    throw InputError(source + ": the checkpoint records " + std::to_string(in_checkpoint.size()) +
                     " options, this run has " + std::to_string(this_run.size()));
  }
}

}  // namespace propsense::train
