#include "propsense/train/dataset.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <random>
#include <set>
#include <sstream>

#include "propsense/train/atomic_file.h"
#include "propsense/train/csv.h"
#include "propsense/train/error.h"

namespace propsense::train {
namespace {

std::string Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<std::string> SplitOn(std::string_view text, char separator) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = text.find(separator, start);
    out.push_back(Trim(text.substr(start, pos == std::string_view::npos ? pos : pos - start)));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return out;
}

bool ParseInt(const std::string& s, long long* value) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

bool IsDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Uniform integer in [0, n) without modulo bias; portable across standard libraries (unlike
// std::uniform_int_distribution and std::shuffle).
std::uint64_t UniformBelow(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t r = rng();
  while (r >= limit) r = rng();
  return r % n;
}

// MATLAB dividerand/divideblock sizes: numVal = round(v Q), numTest = round(t Q), the rest
// trains (dividerand.m, divideblock.m).
void SplitCounts(Eigen::Index q, const DivisionSpec& d, Eigen::Index* n_train, Eigen::Index* n_val,
                 Eigen::Index* n_test) {
  const double sum = d.train + d.validation + d.test;
  *n_val = static_cast<Eigen::Index>(std::llround(d.validation / sum * static_cast<double>(q)));
  *n_test = static_cast<Eigen::Index>(std::llround(d.test / sum * static_cast<double>(q)));
  *n_train = q - *n_val - *n_test;
}

std::string LineOf(const Table& table, Eigen::Index row) {
  const auto& lines = table.source_lines();
  if (static_cast<std::size_t>(row) < lines.size()) {
    return table.source() + ":" + std::to_string(lines[static_cast<std::size_t>(row)]);
  }
  return table.source() + ": row " + std::to_string(row);
}

std::vector<Eigen::Index> ReadIndexFile(const std::string& path, Eigen::Index num_rows) {
  std::vector<Eigen::Index> rows;
  if (path.empty()) return rows;
  const std::string text = ReadFileToString(path);
  std::istringstream in(text);
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string field = Trim(line);
    if (field.empty() || field[0] == '#') continue;
    long long value = 0;
    if (!ParseInt(field, &value)) {
      throw InputError(path + ":" + std::to_string(line_number) +
                       ": expected one 0-based row index, got '" + field + "'");
    }
    if (value < 0 || value >= num_rows) {
      throw InputError(path + ":" + std::to_string(line_number) + ": row index " + field +
                       " is outside the data (0.." + std::to_string(num_rows - 1) + ")");
    }
    rows.push_back(static_cast<Eigen::Index>(value));
  }
  return rows;
}

}  // namespace

int InputSpec::max_delay() const {
  return delays.empty() ? 0 : *std::max_element(delays.begin(), delays.end());
}

std::string InputSpec::ToString() const {
  if (delays.size() == 1 && delays[0] == 0) return column;
  std::string out = column + "@";
  for (std::size_t k = 0; k < delays.size(); ++k) {
    if (k) out += ',';
    out += std::to_string(delays[k]);
  }
  return out;
}

std::string FeatureName(const std::string& column, int delay) {
  return delay == 0 ? column : column + "@" + std::to_string(delay);
}

std::vector<InputSpec> ParseInputList(std::string_view text) {
  std::vector<InputSpec> inputs;
  bool in_delays = false;
  for (const std::string& token : SplitOn(text, ',')) {
    if (token.empty()) throw InputError("inputs '" + std::string(text) + "': empty name");
    if (in_delays && IsDigits(token)) {
      long long d = 0;
      if (!ParseInt(token, &d) || d > 100000) {
        throw InputError("inputs: delay '" + token + "' must be an integer in 0..100000");
      }
      inputs.back().delays.push_back(static_cast<int>(d));
      continue;
    }
    InputSpec spec;
    const std::size_t at = token.find('@');
    in_delays = at != std::string::npos;
    spec.column = Trim(std::string_view(token).substr(0, at));
    if (spec.column.empty()) throw InputError("inputs: '" + token + "' has no column name");
    if (in_delays) {
      spec.delays.clear();
      const std::string first = Trim(std::string_view(token).substr(at + 1));
      long long d = 0;
      if (!IsDigits(first) || !ParseInt(first, &d) || d > 100000) {
        throw InputError("inputs: '" + token +
                         "': expected name@DELAY[,DELAY...] with delays in samples (integers >= 0)");
      }
      spec.delays.push_back(static_cast<int>(d));
    }
    inputs.push_back(std::move(spec));
  }
  for (InputSpec& spec : inputs) {
    std::vector<int> sorted = spec.delays;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      throw InputError("inputs: '" + spec.ToString() + "' repeats a delay");
    }
    spec.delays = sorted;
  }
  return inputs;
}

std::vector<std::string> ParseNameList(std::string_view text, std::string_view what) {
  std::vector<std::string> names = SplitOn(text, ',');
  for (const auto& name : names) {
    if (name.empty()) throw InputError(std::string(what) + " '" + std::string(text) + "': empty name");
  }
  return names;
}

std::string_view ToString(DivisionMethod method) {
  switch (method) {
    case DivisionMethod::kRandom: return "random";
    case DivisionMethod::kBlock: return "block";
    case DivisionMethod::kInterleaved: return "interleaved";
    case DivisionMethod::kColumn: return "column";
    case DivisionMethod::kIndex: return "index";
    case DivisionMethod::kAll: return "all";
  }
  return "unknown";
}

std::string_view ToString(Split split) {
  switch (split) {
    case Split::kTrain: return "train";
    case Split::kValidation: return "validation";
    case Split::kTest: return "test";
    case Split::kUnused: return "unused";
  }
  return "unknown";
}

bool DivisionSpec::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (method == DivisionMethod::kRandom || method == DivisionMethod::kBlock ||
      method == DivisionMethod::kInterleaved) {
    for (const auto& [name, v] : {std::pair<const char*, double>{"train", train},
                                  {"validation", validation}, {"test", test}}) {
      if (!std::isfinite(v) || v < 0.0 || v > 1.0) {
        return fail(std::string("division.") + name + " must be in [0, 1]");
      }
    }
    if (!(train > 0.0)) return fail("division.train must be > 0");
    if (std::abs(train + validation + test - 1.0) > 1e-6) {
      return fail("division fractions must sum to 1 (train + validation + test = " +
                  FormatDouble(train + validation + test) + ")");
    }
  }
  if (method == DivisionMethod::kColumn && column.empty()) return fail("division.column is empty");
  if (method == DivisionMethod::kIndex && train_file.empty()) {
    return fail("division.train_file is empty");
  }
  if (chunk_rows < 0) return fail("division.chunk_rows must be >= 0");
  return true;
}

std::string DivisionSpec::ToString() const {
  switch (method) {
    case DivisionMethod::kRandom:
    case DivisionMethod::kBlock:
    case DivisionMethod::kInterleaved:
      return std::string(train::ToString(method)) + ":" + FormatDouble(train) + "," +
             FormatDouble(validation) + "," + FormatDouble(test);
    case DivisionMethod::kColumn: return "column:" + column;
    case DivisionMethod::kIndex: return "index:" + train_file + "," + validation_file + "," + test_file;
    case DivisionMethod::kAll: return "all";
  }
  return "unknown";
}

DivisionSpec ParseDivision(std::string_view text) {
  const std::string kExpected =
      "expected random:TRAIN,VALIDATION,TEST | block:TRAIN,VALIDATION,TEST | "
      "interleaved:TRAIN,VALIDATION,TEST | column:NAME | index:TRAIN_FILE,VALIDATION_FILE,TEST_FILE"
      " | all";
  const std::string whole = Trim(text);
  const std::size_t colon = whole.find(':');
  const std::string kind = whole.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : whole.substr(colon + 1);
  auto bad = [&](const std::string& why) {
    return InputError("division '" + whole + "': " + why);
  };
  DivisionSpec spec;
  if (kind == "random" || kind == "block" || kind == "interleaved") {
    spec.method = kind == "random" ? DivisionMethod::kRandom
                  : kind == "block" ? DivisionMethod::kBlock
                                    : DivisionMethod::kInterleaved;
    if (colon != std::string::npos) {
      const std::vector<std::string> parts = SplitOn(rest, ',');
      if (parts.size() != 3) {
        throw bad("expected three fractions TRAIN,VALIDATION,TEST after '" + kind + ":', got " +
                  std::to_string(parts.size()));
      }
      double v[3];
      const char* names[3] = {"train", "validation", "test"};
      for (int k = 0; k < 3; ++k) {
        if (!ParseDouble(parts[static_cast<std::size_t>(k)], &v[k])) {
          throw bad(std::string(names[k]) + " fraction '" + parts[static_cast<std::size_t>(k)] +
                    "' is not a number");
        }
      }
      spec.train = v[0];
      spec.validation = v[1];
      spec.test = v[2];
    }
  } else if (kind == "column") {
    spec.method = DivisionMethod::kColumn;
    spec.column = rest;
    if (rest.empty()) throw bad("expected column:NAME (a text column of train/validation/test)");
  } else if (kind == "index") {
    spec.method = DivisionMethod::kIndex;
    const std::vector<std::string> parts = SplitOn(rest, ',');
    if (parts.size() != 3 || parts[0].empty()) {
      throw bad("expected index:TRAIN_FILE,VALIDATION_FILE,TEST_FILE (validation and test may be "
                "empty)");
    }
    spec.train_file = parts[0];
    spec.validation_file = parts[1];
    spec.test_file = parts[2];
  } else if (kind == "all" && colon == std::string::npos) {
    spec.method = DivisionMethod::kAll;
    spec.train = 1.0;
    spec.validation = spec.test = 0.0;
  } else {
    throw bad(kExpected);
  }
  std::string error;
  if (!spec.IsValid(&error)) throw bad(error);
  return spec;
}

bool TimeSeriesOptions::IsValid(std::string* error) const {
  if (!(gap_factor > 1.0) || !std::isfinite(gap_factor)) {
    if (error) *error = "time_series.gap_factor must be finite and > 1";
    return false;
  }
  return true;
}

bool DatasetOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (inputs.empty()) return fail("dataset.inputs is empty");
  if (outputs.empty()) return fail("dataset.outputs is empty");
  std::set<std::string> seen_inputs, seen_outputs;
  for (const auto& in : inputs) {
    if (in.column.empty()) return fail("dataset.inputs holds an empty column name");
    if (in.delays.empty()) return fail("dataset.inputs '" + in.column + "' has no delays (use 0)");
    for (int d : in.delays) {
      if (d < 0) return fail("dataset.inputs '" + in.column + "' has a negative delay");
    }
    if (!seen_inputs.insert(in.column).second) {
      return fail("dataset.inputs names '" + in.column + "' twice (list all its delays once)");
    }
  }
  for (const auto& out : outputs) {
    if (!seen_outputs.insert(out).second) return fail("dataset.outputs names '" + out + "' twice");
    if (seen_inputs.count(out)) {
      return fail("column '" + out + "' is both an input and an output");
    }
  }
  std::string sub;
  if (!division.IsValid(&sub)) return fail(sub);
  if (!time_series.IsValid(&sub)) return fail(sub);
  return true;
}

const std::vector<Eigen::Index>& Dataset::indices(Split split) const {
  static const std::vector<Eigen::Index> kEmpty;
  switch (split) {
    case Split::kTrain: return train;
    case Split::kValidation: return validation;
    case Split::kTest: return test;
    case Split::kUnused: return kEmpty;
  }
  return kEmpty;
}

Matrix Dataset::Columns(const Matrix& m, const std::vector<Eigen::Index>& columns) {
  Matrix out(m.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k) {
    out.col(static_cast<Eigen::Index>(k)) = m.col(columns[k]);
  }
  return out;
}

std::vector<Eigen::Index> RunIds(const Table& table, const TimeSeriesOptions& options) {
  const Eigen::Index n = table.num_rows();
  std::vector<Eigen::Index> run(static_cast<std::size_t>(n), 0);
  std::vector<bool> boundary(static_cast<std::size_t>(n), false);
  if (!options.segment_column.empty() && table.HasColumn(options.segment_column)) {
    if (table.IsTextColumn(options.segment_column)) {
      const auto& seg = table.TextColumn(options.segment_column);
      for (Eigen::Index i = 1; i < n; ++i) {
        if (seg[static_cast<std::size_t>(i)] != seg[static_cast<std::size_t>(i - 1)]) {
          boundary[static_cast<std::size_t>(i)] = true;
        }
      }
    } else {
      const Eigen::Ref<const Eigen::VectorXd> seg = table.Column(options.segment_column);
      for (Eigen::Index i = 1; i < n; ++i) {
        if (!(seg(i) == seg(i - 1))) boundary[static_cast<std::size_t>(i)] = true;
      }
    }
  }
  if (!options.time_column.empty() && table.HasColumn(options.time_column) &&
      !table.IsTextColumn(options.time_column) && n > 1) {
    const Eigen::Ref<const Eigen::VectorXd> t = table.Column(options.time_column);
    std::vector<double> steps;
    for (Eigen::Index i = 1; i < n; ++i) {
      const double dt = t(i) - t(i - 1);
      if (dt > 0.0 && !boundary[static_cast<std::size_t>(i)]) steps.push_back(dt);
    }
    double median = 0.0;
    if (!steps.empty()) {
      std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2),
                       steps.end());
      median = steps[steps.size() / 2];
    }
    for (Eigen::Index i = 1; i < n; ++i) {
      const double dt = t(i) - t(i - 1);
      if (!(dt > 0.0) || dt > options.gap_factor * median) boundary[static_cast<std::size_t>(i)] = true;
    }
  }
  for (Eigen::Index i = 1; i < n; ++i) {
    run[static_cast<std::size_t>(i)] =
        run[static_cast<std::size_t>(i - 1)] + (boundary[static_cast<std::size_t>(i)] ? 1 : 0);
  }
  return run;
}

std::vector<Split> AssignSplits(const Table& table, const DivisionSpec& division,
                                std::uint64_t seed, int max_delay) {
  std::string error;
  if (!division.IsValid(&error)) throw InputError(error);
  const Eigen::Index n = table.num_rows();
  std::vector<Split> split(static_cast<std::size_t>(n), Split::kUnused);
  const int chunk = division.chunk_rows > 0 ? division.chunk_rows
                    : max_delay > 0          ? 10 * (max_delay + 1)
                                             : 1;
  const Eigen::Index num_chunks = (n + chunk - 1) / chunk;
  auto set_chunk = [&](Eigen::Index c, Split s) {
    for (Eigen::Index i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) {
      split[static_cast<std::size_t>(i)] = s;
    }
  };
  switch (division.method) {
    case DivisionMethod::kAll:
      std::fill(split.begin(), split.end(), Split::kTrain);
      break;
    case DivisionMethod::kBlock: {
      Eigen::Index nt, nv, ns;
      SplitCounts(n, division, &nt, &nv, &ns);
      for (Eigen::Index i = 0; i < n; ++i) {
        split[static_cast<std::size_t>(i)] =
            i < nt ? Split::kTrain : i < nt + nv ? Split::kValidation : Split::kTest;
      }
      break;
    }
    case DivisionMethod::kRandom: {
      Eigen::Index nt, nv, ns;
      SplitCounts(num_chunks, division, &nt, &nv, &ns);
      std::vector<Eigen::Index> order(static_cast<std::size_t>(num_chunks));
      for (Eigen::Index c = 0; c < num_chunks; ++c) order[static_cast<std::size_t>(c)] = c;
      std::mt19937_64 rng(seed);
      for (Eigen::Index k = num_chunks - 1; k > 0; --k) {  // Fisher–Yates
        const auto j = static_cast<Eigen::Index>(UniformBelow(rng, static_cast<std::uint64_t>(k + 1)));
        std::swap(order[static_cast<std::size_t>(k)], order[static_cast<std::size_t>(j)]);
      }
      for (Eigen::Index k = 0; k < num_chunks; ++k) {
        set_chunk(order[static_cast<std::size_t>(k)],
                  k < nt ? Split::kTrain : k < nt + nv ? Split::kValidation : Split::kTest);
      }
      break;
    }
    case DivisionMethod::kInterleaved: {
      // Each unit goes to the split furthest below its share so far (exact proportions,
      // evenly interleaved, deterministic).
      const double sum = division.train + division.validation + division.test;
      const double share[3] = {division.train / sum, division.validation / sum, division.test / sum};
      double count[3] = {0.0, 0.0, 0.0};
      for (Eigen::Index c = 0; c < num_chunks; ++c) {
        int best = 0;
        double best_deficit = -1e300;
        for (int s = 0; s < 3; ++s) {
          if (share[s] <= 0.0) continue;
          const double deficit = share[s] * static_cast<double>(c + 1) - count[s];
          if (deficit > best_deficit + 1e-12) {
            best_deficit = deficit;
            best = s;
          }
        }
        count[best] += 1.0;
        set_chunk(c, static_cast<Split>(best));
      }
      break;
    }
    case DivisionMethod::kColumn: {
      if (!table.HasColumn(division.column)) {
        throw InputError(table.source() + ": no split column '" + division.column + "'");
      }
      if (!table.IsTextColumn(division.column)) {
        throw InputError(table.source() + ": split column '" + division.column +
                         "' must be a text column of train/validation/test");
      }
      const auto& values = table.TextColumn(division.column);
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::string& v = values[static_cast<std::size_t>(i)];
        Split s;
        if (v == "train") s = Split::kTrain;
        else if (v == "validation") s = Split::kValidation;
        else if (v == "test") s = Split::kTest;
        else {
          throw InputError(LineOf(table, i) + ": column '" + division.column +
                           "': expected train, validation or test, got '" + v + "'");
        }
        split[static_cast<std::size_t>(i)] = s;
      }
      break;
    }
    case DivisionMethod::kIndex: {
      const std::string* files[3] = {&division.train_file, &division.validation_file,
                                     &division.test_file};
      for (int s = 0; s < 3; ++s) {
        for (const Eigen::Index row : ReadIndexFile(*files[s], n)) {
          Split& slot = split[static_cast<std::size_t>(row)];
          if (slot != Split::kUnused) {
            throw InputError(*files[s] + ": row " + std::to_string(row) + " is already in the " +
                             std::string(ToString(slot)) + " set");
          }
          slot = static_cast<Split>(s);
        }
      }
      break;
    }
  }
  return split;
}

namespace {

struct ColumnRef {
  Eigen::Index index;
  std::string name;
};

void CheckFinite(const Table& table, const std::string& column) {
  const Eigen::Ref<const Eigen::VectorXd> values = table.Column(column);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values(i))) {
      throw InputError(LineOf(table, i) + ": column '" + column + "': expected a finite number, got " +
                       FormatDouble(values(i)));
    }
  }
}

// Rows i whose whole window i - D .. i lies in one run.
std::vector<bool> HasHistory(const std::vector<Eigen::Index>& run, int max_delay) {
  std::vector<bool> ok(run.size(), false);
  for (std::size_t i = static_cast<std::size_t>(max_delay); i < run.size(); ++i) {
    ok[i] = run[i - static_cast<std::size_t>(max_delay)] == run[i];
  }
  return ok;
}

void FillFeatures(const Table& table, const std::vector<InputSpec>& inputs, Eigen::Index row,
                  Eigen::Ref<Vector> out) {
  Eigen::Index f = 0;
  for (const InputSpec& in : inputs) {
    const Eigen::Ref<const Eigen::VectorXd> column = table.Column(in.column);
    for (int d : in.delays) out(f++) = column(row - d);
  }
}

int MaxDelay(const std::vector<InputSpec>& inputs) {
  int d = 0;
  for (const auto& in : inputs) d = std::max(d, in.max_delay());
  return d;
}

std::vector<std::string> FeatureNames(const std::vector<InputSpec>& inputs) {
  std::vector<std::string> names;
  for (const auto& in : inputs) {
    for (int d : in.delays) names.push_back(FeatureName(in.column, d));
  }
  return names;
}

}  // namespace

Dataset BuildDataset(const Table& table, const DatasetOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  for (const auto& in : options.inputs) {
    table.NumericIndex(in.column);  // throws naming an unknown or text column
    CheckFinite(table, in.column);
  }
  for (const auto& out : options.outputs) {
    table.NumericIndex(out);
    CheckFinite(table, out);
  }
  Dataset ds;
  ds.inputs = options.inputs;
  ds.outputs = options.outputs;
  ds.feature_names = FeatureNames(options.inputs);
  ds.max_delay = MaxDelay(options.inputs);
  const int d_max = ds.max_delay;

  const std::vector<Split> split = AssignSplits(table, options.division, options.seed, d_max);
  const std::vector<bool> history = HasHistory(RunIds(table, options.time_series), d_max);
  const Eigen::Index n = table.num_rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Split s = split[static_cast<std::size_t>(i)];
    if (s == Split::kUnused) {
      ++ds.rows_unassigned;
      continue;
    }
    if (!history[static_cast<std::size_t>(i)]) {
      ++ds.rows_without_history;
      continue;
    }
    bool same = true;
    for (Eigen::Index j = i - d_max; j < i; ++j) same = same && split[static_cast<std::size_t>(j)] == s;
    if (!same) {
      ++ds.rows_straddling_splits;
      continue;
    }
    const Eigen::Index sample = static_cast<Eigen::Index>(ds.rows.size());
    ds.rows.push_back(i);
    (s == Split::kTrain ? ds.train : s == Split::kValidation ? ds.validation : ds.test).push_back(sample);
  }
  const Eigen::Index num_samples = static_cast<Eigen::Index>(ds.rows.size());
  ds.features.resize(static_cast<Eigen::Index>(ds.feature_names.size()), num_samples);
  ds.targets.resize(static_cast<Eigen::Index>(ds.outputs.size()), num_samples);
  for (Eigen::Index k = 0; k < num_samples; ++k) {
    const Eigen::Index row = ds.rows[static_cast<std::size_t>(k)];
    FillFeatures(table, ds.inputs, row, ds.features.col(k));
    for (std::size_t o = 0; o < ds.outputs.size(); ++o) {
      ds.targets(static_cast<Eigen::Index>(o), k) = table.Column(ds.outputs[o])(row);
    }
  }

  const std::string counts = std::to_string(ds.train.size()) + " training, " +
                             std::to_string(ds.validation.size()) + " validation, " +
                             std::to_string(ds.test.size()) + " test samples from " +
                             std::to_string(n) + " rows";
  const DivisionSpec& div = options.division;
  const bool fractions = div.method == DivisionMethod::kRandom ||
                         div.method == DivisionMethod::kBlock ||
                         div.method == DivisionMethod::kInterleaved;
  if (ds.train.size() < 2 || (fractions && div.validation > 0.0 && ds.validation.empty()) ||
      (fractions && div.test > 0.0 && ds.test.empty())) {
    throw InputError(table.source() + ": too few rows for the division " + div.ToString() + " (" +
                     counts + (d_max > 0 ? ", largest delay " + std::to_string(d_max) : "") +
                     "); need at least 2 training samples and 1 in each requested set");
  }
  bool any_varies = false;
  for (Eigen::Index f = 0; f < ds.features.rows() && !any_varies; ++f) {
    double lo = ds.features(f, ds.train[0]), hi = lo;
    for (const Eigen::Index k : ds.train) {
      lo = std::min(lo, ds.features(f, k));
      hi = std::max(hi, ds.features(f, k));
    }
    any_varies = hi > lo;
  }
  if (!any_varies) {
    throw InputError(table.source() + ": every input is constant on the training rows (" + counts +
                     "); nothing to learn from");
  }
  return ds;
}

Features BuildFeatures(const Table& table, const std::vector<InputSpec>& inputs,
                       const TimeSeriesOptions& options) {
  for (const auto& in : inputs) {
    table.NumericIndex(in.column);
  }
  const int d_max = MaxDelay(inputs);
  const std::vector<bool> history = HasHistory(RunIds(table, options), d_max);
  Features out;
  for (Eigen::Index i = 0; i < table.num_rows(); ++i) {
    if (history[static_cast<std::size_t>(i)]) out.rows.push_back(i);
  }
  Eigen::Index num_features = 0;
  for (const auto& in : inputs) num_features += static_cast<Eigen::Index>(in.delays.size());
  out.values.resize(num_features, static_cast<Eigen::Index>(out.rows.size()));
  for (std::size_t k = 0; k < out.rows.size(); ++k) {
    FillFeatures(table, inputs, out.rows[k], out.values.col(static_cast<Eigen::Index>(k)));
  }
  return out;
}

}  // namespace propsense::train
