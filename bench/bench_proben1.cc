// Proben1 (Prechelt 1994) regression benchmark: building1-3 and flare1-3.
//
//   bench_proben1 PROBEN1_FOLDER [--runs N] [--problems building1,flare2,...] [--no-lm]
//
// The folder holds the original .dt files (7 header lines, then one example per line: inputs then
// outputs; training, validation and test examples in that order). Prechelt's protocol
// (L. Prechelt, "PROBEN1 - A Set of Neural Network Benchmark Problems and Benchmarking Rules",
// TR 21/94, Univ. Karlsruhe, 1994, sections 2.6, 3.2, 3.3):
//   - the files' own 50/25/25 split in file order; no input or output scaling;
//   - squared error percentage E = 100 (o_max - o_min) / (N P) sum (o - t)^2, with [0, 1] outputs;
//   - RPROP, one weight update per epoch; linear nets eta+ 1.2, Delta0 in [0.005, 0.02], weights
//     in [-0.01, 0.01]; MLPs eta+ 1.1, Delta0 in [0.05, 0.2], weights in [-0.5, 0.5]; eta- 0.5,
//     Delta_max 50, Delta_min 0;
//   - hidden units y = x / (1 + |x|) (Elliott); outputs linear (l) or sigmoid (s; here logsig);
//   - validation error every 5 epochs; stop at the first GL5 event (GL = 100 (E_va / E_opt - 1) > 5)
//     or when the training progress P5 = 1000 (mean E_tr over the strip / min E_tr over it - 1)
//     < 0.1, or at 3000 epochs; the test error is taken at the epoch of minimum validation error.
// MLP architectures: Prechelt's pivot architectures (Table 9), trained without shortcut
// connections as in his Table 11.
// Then SCG and LM with MATLAB defaults (fitnet-like: mapminmax, tansig hidden, purelin output,
// max_fail 6, best-validation weights) on the same splits, linear and the same hidden sizes.
// Each configuration runs N times (seeds 1..N); mean and sample standard deviation of the test
// squared error percentage are printed next to Prechelt's published figures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "propsense/train/dataset.h"
#include "propsense/train/metrics.h"
#include "propsense/train/minimizer.h"
#include "propsense/train/network.h"
#include "propsense/train/trainer.h"

namespace {

using propsense::train::Matrix;
using propsense::train::Vector;
namespace pt = propsense::train;

// Prechelt 1994, TR 21/94: Table 4 (linear nets, 10 runs), Table 9 pivot architecture,
// Table 11 (the pivot architectures without shortcut connections, 60 runs): test set squared
// error percentage, mean and standard deviation.
struct Published {
  const char* name;
  double linear_mean, linear_sd;
  int hidden1, hidden2;
  bool sigmoid_output;
  double no_shortcut_mean, no_shortcut_sd;
};
constexpr Published kPublished[] = {
    {"building1", 0.78, 0.02, 16, 0, false, 1.36, 0.63},
    {"building2", 0.35, 0.00, 16, 8, false, 0.28, 0.20},
    {"building3", 0.38, 0.08, 16, 8, true, 0.26, 0.01},
    {"flare1", 0.52, 0.01, 32, 0, true, 0.54, 0.01},
    {"flare2", 0.31, 0.02, 32, 0, true, 0.32, 0.01},
    {"flare3", 0.35, 0.00, 24, 0, true, 0.36, 0.01},
};

struct Problem {
  std::string name;
  Matrix x[3], y[3];  // train, validation, test: features x examples
};

Problem ReadProben1(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  int counts[7] = {0, 0, 0, 0, 0, 0, 0};
  const char* keys[7] = {"bool_in=", "real_in=", "bool_out=", "real_out=", "training_examples=",
                         "validation_examples=", "test_examples="};
  std::string line;
  for (int k = 0; k < 7; ++k) {
    std::getline(in, line);
    if (line.rfind(keys[k], 0) != 0) throw std::runtime_error(path + ": expected " + keys[k]);
    counts[k] = std::stoi(line.substr(std::string(keys[k]).size()));
  }
  const int n_in = counts[0] + counts[1];
  // bool_out/real_out are not trusted to choose a loss (hearta quirk): all outputs are analog.
  const int n_out = counts[2] + counts[3];
  Problem p;
  p.name = name;
  for (int s = 0; s < 3; ++s) {
    p.x[s].resize(n_in, counts[4 + s]);
    p.y[s].resize(n_out, counts[4 + s]);
    for (int e = 0; e < counts[4 + s]; ++e) {
      if (!std::getline(in, line)) throw std::runtime_error(path + ": too few examples");
      std::istringstream fields(line);
      for (int f = 0; f < n_in; ++f) fields >> p.x[s](f, e);
      for (int f = 0; f < n_out; ++f) fields >> p.y[s](f, e);
      if (!fields) throw std::runtime_error(path + ": short line");
    }
  }
  return p;
}

struct RunResult {
  double test_sep = 0.0, validation_sep = 0.0;
  int epochs = 0, best_epoch = 0;
  double seconds = 0.0;
};

struct Stats {
  std::vector<double> test, epochs, seconds;
  void Add(const RunResult& r) {
    test.push_back(r.test_sep);
    epochs.push_back(r.epochs);
    seconds.push_back(r.seconds);
  }
  static double Mean(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
  }
  static double Sd(const std::vector<double>& v) {
    if (v.size() < 2) return 0.0;
    const double m = Mean(v);
    double s = 0.0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  }
};

pt::Table ToTable(const Problem& p) {
  const Eigen::Index n_in = p.x[0].rows(), n_out = p.y[0].rows();
  const Eigen::Index n = p.x[0].cols() + p.x[1].cols() + p.x[2].cols();
  Matrix v(n, n_in + n_out);
  std::vector<std::string> names, split;
  for (Eigen::Index f = 0; f < n_in; ++f) names.push_back("in" + std::to_string(f));
  for (Eigen::Index f = 0; f < n_out; ++f) names.push_back("out" + std::to_string(f));
  Eigen::Index row = 0;
  const char* labels[3] = {"train", "validation", "test"};
  for (int s = 0; s < 3; ++s) {
    for (Eigen::Index e = 0; e < p.x[s].cols(); ++e, ++row) {
      v.row(row) << p.x[s].col(e).transpose(), p.y[s].col(e).transpose();
      split.push_back(labels[s]);
    }
  }
  pt::Table t(names, v);
  t.AddTextColumn("split", split);
  t.set_source(p.name);
  return t;
}

double TestSep(const pt::TrainReport& report) {
  for (const auto& m : report.metrics) {
    if (m.split != pt::Split::kTest) continue;
    double mse = 0.0;
    for (const auto& o_metrics : m.outputs) mse += o_metrics.mse;
    return 100.0 * mse / static_cast<double>(m.outputs.size());  // outputs in [0, 1]
  }
  return std::nan("");
}

// Prechelt's RPROP protocol with GL5 / P5 stopping, through the library call the CLI makes
// (TrainNetwork): the same as
//   propsense train --division column:split --scaling none --algorithm rprop --stop gl:5
//       --strip 5 --min-progress 0.1 --epochs 3000 --min-grad 0 ...
// plus the options the CLI does not expose (Proben1 RPROP steps, uniform initial weights,
// constant inputs kept).
RunResult RunRpropProben1(const Problem& p, const pt::Table& table, const std::vector<int>& hidden,
                          bool sigmoid_output, unsigned seed) {
  const bool linear = hidden.empty();
  pt::TrainOptions o;
  for (Eigen::Index f = 0; f < p.x[0].rows(); ++f) o.inputs.push_back({"in" + std::to_string(f), {0}});
  for (Eigen::Index f = 0; f < p.y[0].rows(); ++f) o.outputs.push_back("out" + std::to_string(f));
  o.hidden_sizes = hidden;
  o.hidden_activation = pt::Activation::kElliott;
  o.output_activation = sigmoid_output ? pt::Activation::kLogistic : pt::Activation::kLinear;
  o.division = pt::ParseDivision("column:split");
  for (pt::ScalerOptions* scaling : {&o.input_scaling, &o.output_scaling}) {
    scaling->method = pt::ScalingMethod::kNone;  // Proben1's own [0, 1] encoding
    scaling->remove_constant_rows = false;
  }
  o.initialization = pt::Initialization::kUniform;
  o.initialization_range = linear ? 0.01 : 0.5;
  o.minimizer.algorithm = pt::Algorithm::kRprop;
  o.minimizer.rprop = linear ? pt::RpropOptions::Proben1Linear() : pt::RpropOptions::Proben1Mlp();
  pt::StoppingCriteria& stop = o.minimizer.stopping;
  stop.max_epochs = 3000;
  stop.min_gradient = 0.0;
  stop.validation_rule = pt::ValidationRule::kGeneralizationLoss;  // GL_5
  stop.rule_alpha = 5.0;
  stop.strip_length = 5;
  stop.min_training_progress = 0.1;  // P_5 < 0.1
  o.seed = seed;  // initial weights, the random Delta0 (restart 0 uses the seed itself)
  o.threads = 1;
  o.data_hash = std::string(16, '0');  // the bench does not hash the file
  const auto start = std::chrono::steady_clock::now();
  const pt::TrainReport report = pt::TrainNetwork(table, o);
  RunResult r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.epochs = report.summary.epochs;
  r.best_epoch = report.summary.best_epoch;
  r.test_sep = TestSep(report);  // at the best-validation strip end
  return r;
}

// MATLAB-default training (mapminmax, max_fail 6) through the library facade.
RunResult RunMatlab(const Problem& p, const pt::Table& table, pt::Algorithm algorithm,
                    const std::vector<int>& hidden, unsigned seed) {
  pt::TrainOptions o;
  for (Eigen::Index f = 0; f < p.x[0].rows(); ++f) o.inputs.push_back({"in" + std::to_string(f), {0}});
  for (Eigen::Index f = 0; f < p.y[0].rows(); ++f) o.outputs.push_back("out" + std::to_string(f));
  o.hidden_sizes = hidden;
  o.division = pt::ParseDivision("column:split");
  o.minimizer.algorithm = algorithm;
  o.seed = seed;
  o.threads = 1;
  o.data_hash = std::string(16, '0');  // the bench does not hash the file
  const auto start = std::chrono::steady_clock::now();
  const pt::TrainReport report = pt::TrainNetwork(table, o);
  RunResult r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.epochs = report.summary.epochs;
  r.best_epoch = report.summary.best_epoch;
  r.test_sep = TestSep(report);
  return r;
}

void PrintRow(const std::string& problem, const std::string& method, const std::string& arch,
              const Stats& s, const std::string& published) {
  std::printf("%-10s %-13s %-8s %4zu  %7.4f +- %6.4f  %7.0f  %7.2f   %s\n", problem.c_str(),
              method.c_str(), arch.c_str(), s.test.size(), Stats::Mean(s.test), Stats::Sd(s.test),
              Stats::Mean(s.epochs), Stats::Mean(s.seconds), published.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PROBEN1_FOLDER [--runs N] [--problems a,b] [--no-lm]\n", argv[0]);
    return 2;
  }
  const std::string folder = argv[1];
  int runs = 10;
  bool lm = true;
  std::vector<std::string> only;
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--runs" && k + 1 < argc) runs = std::stoi(argv[++k]);
    else if (arg == "--no-lm") lm = false;
    else if (arg == "--problems" && k + 1 < argc) only = pt::ParseNameList(argv[++k], "problems");
    else {
      std::fprintf(stderr, "unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  std::printf("Proben1 test squared error percentage, mean +- sd over runs (seeds 1..%d)\n", runs);
  std::printf("%-10s %-13s %-8s %4s  %18s  %7s  %7s   %s\n", "problem", "method", "arch", "runs",
              "test SEP", "epochs", "s/run", "Prechelt 1994 (T4 linear / T11 no-shortcut)");
  for (const Published& pub : kPublished) {
    if (!only.empty() && std::find(only.begin(), only.end(), pub.name) == only.end()) continue;
    const Problem p = ReadProben1(folder + "/" + pub.name + ".dt", pub.name);
    const pt::Table table = ToTable(p);
    std::vector<int> hidden = {pub.hidden1};
    if (pub.hidden2 > 0) hidden.push_back(pub.hidden2);
    const std::string arch = std::to_string(pub.hidden1) + "+" + std::to_string(pub.hidden2) +
                             (pub.sigmoid_output ? " s" : " l");
    char linear_pub[64], mlp_pub[64];
    std::snprintf(linear_pub, sizeof linear_pub, "%.2f +- %.2f", pub.linear_mean, pub.linear_sd);
    std::snprintf(mlp_pub, sizeof mlp_pub, "%.2f +- %.2f", pub.no_shortcut_mean, pub.no_shortcut_sd);

    Stats s_linear;
    for (int r = 1; r <= runs; ++r) {
      s_linear.Add(RunRpropProben1(p, table, {}, false, static_cast<unsigned>(r)));
    }
    PrintRow(pub.name, "rprop-GL5", "linear", s_linear, linear_pub);
    Stats s_mlp;
    for (int r = 1; r <= runs; ++r) {
      s_mlp.Add(RunRpropProben1(p, table, hidden, pub.sigmoid_output, static_cast<unsigned>(r)));
    }
    PrintRow(pub.name, "rprop-GL5", arch, s_mlp, mlp_pub);

    const std::string hidden_arch = std::to_string(pub.hidden1) + "+" + std::to_string(pub.hidden2) + " l";
    for (const pt::Algorithm algorithm : {pt::Algorithm::kScaledConjugateGradient, pt::Algorithm::kLevenbergMarquardt}) {
      if (algorithm == pt::Algorithm::kLevenbergMarquardt && !lm) continue;
      const std::string name = std::string(pt::MatlabName(algorithm)) + "-mf6";
      Stats s_lin, s_net;
      for (int r = 1; r <= runs; ++r) s_lin.Add(RunMatlab(p, table, algorithm, {}, static_cast<unsigned>(r)));
      PrintRow(pub.name, name, "linear", s_lin, linear_pub);
      for (int r = 1; r <= runs; ++r) s_net.Add(RunMatlab(p, table, algorithm, hidden, static_cast<unsigned>(r)));
      PrintRow(pub.name, name, hidden_arch, s_net, mlp_pub);
    }
  }
  return 0;
}
