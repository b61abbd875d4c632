// Levenberg–Marquardt at scale: the normal equations J^T J, J^T e (NetworkObjective::
// EvaluateNormalEquations) and one trainlm epoch, by the Eigen path (today's: rankUpdate on
// 64 KiB Jacobian slices, this build's Eigen SIMD) and the BLAS path (dsyrk / dgemv on 2 MiB
// slices), on 1 and 2 threads, all measured in the same run so the ratios compare like with like.
//
//   bench_lm [--nets 2-10-1,2-30-1,16-50-1] [--rows 1000,10000,100000] [--seconds 0.5]
//            [--epochs 5] [--scaling-rows 10000,100000,1000000] [--no-epoch] [--no-scaling]
//
// Times are wall-clock (threads), the best of repeated calls within --seconds (at least two
// after a warm-up): on a shared machine the best is the least disturbed. Lines starting with
// RESULT are for scripts. Data: 2-input nets y = sin(2 x1) cos(x2); 16-input nets the smooth
// y = sin(x . a) + 0.5 cos(2 x1 x2) (a fixed, |a| ~ 1), inputs uniform in [-1, 1].
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "propsense/train/minimizer.h"
#include "propsense/train/network.h"
#include "propsense/train/network_objective.h"
#include "propsense/train/parallel.h"

namespace {

using propsense::train::Algorithm;
using propsense::train::InitializationOptions;
using propsense::train::Matrix;
using propsense::train::MinimizerOptions;
using propsense::train::NetworkObjective;
using propsense::train::NetworkObjectiveOptions;
using propsense::train::NetworkSpec;
using propsense::train::Vector;

double CpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) items.push_back(item);
  return items;
}

// "16-50-1" -> inputs 16, hidden {50}, outputs 1 (tansig hidden, purelin output).
NetworkSpec ParseNet(const std::string& text) {
  std::vector<int> sizes;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, '-')) sizes.push_back(std::stoi(item));
  NetworkSpec spec;
  spec.num_inputs = sizes.front();
  spec.hidden_sizes.assign(sizes.begin() + 1, sizes.end() - 1);
  spec.num_outputs = sizes.back();
  return spec;
}

void MakeData(int inputs, Eigen::Index rows, Matrix* x, Matrix* t) {
  std::mt19937_64 rng(2024);
  auto uniform = [&rng] { return -1.0 + 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  x->resize(inputs, rows);
  t->resize(1, rows);
  Vector a(inputs);
  for (int i = 0; i < inputs; ++i) a(i) = (i % 2 == 0 ? 1.0 : -0.7) / std::sqrt(0.25 * inputs + 1.0);
  for (Eigen::Index s = 0; s < rows; ++s) {
    for (int i = 0; i < inputs; ++i) (*x)(i, s) = uniform();
    if (inputs == 2) {
      (*t)(0, s) = std::sin(2.0 * (*x)(0, s)) * std::cos((*x)(1, s));
    } else {
      (*t)(0, s) = std::sin(x->col(s).dot(a)) + 0.5 * std::cos(2.0 * (*x)(0, s) * (*x)(1, s));
    }
  }
}

struct Variant {
  const char* name;
  bool blas;
  int threads;
  bool pairs;
};
// "eigen" is today's path exactly (Jacobian slices of 64 KiB, rankUpdate, one thread);
// "dsyrk" the BLAS path without the first-layer pair products; "blas" and "blas-2t" the default
// BLAS path (pairs where they pay) on 1 and 2 threads.
const Variant kVariants[] = {
    {"eigen", false, 1, false}, {"dsyrk", true, 1, false}, {"blas", true, 1, true},
    {"blas-2t", true, 2, true}};
constexpr int kNumVariants = 4;

NetworkObjectiveOptions OptionsFor(const Variant& v) {
  NetworkObjectiveOptions o;
  o.use_blas = v.blas;
  o.threads = v.threads;
  o.first_layer_pairs = v.pairs ? NetworkObjectiveOptions::FirstLayerPairs::kAuto
                                : NetworkObjectiveOptions::FirstLayerPairs::kNever;
  return o;
}

// Best wall time of one EvaluateNormalEquations call; *critical gets the best critical-path CPU
// time (the slowest chunk's thread CPU time: the wall time on an idle machine, without the
// thread starts).
double TimeNormalEquations(NetworkObjective& objective, const Vector& x, double seconds,
                           double* check, double* critical = nullptr) {
  Vector jt_r;
  Matrix jt_j;
  double sse = 0.0;
  objective.EvaluateNormalEquations(x, &sse, &jt_r, &jt_j);  // warm-up, sizes the outputs
  double best = 1e300;
  double best_critical = 1e300;
  const double start = Now();
  int runs = 0;
  while (runs < 2 || Now() - start < seconds) {
    const double t = Now();
    objective.EvaluateNormalEquations(x, &sse, &jt_r, &jt_j);
    best = std::min(best, Now() - t);
    best_critical = std::min(best_critical, objective.last_critical_path_cpu_seconds());
    ++runs;
  }
  *check = jt_j.trace();
  if (critical != nullptr) *critical = best_critical;
  return best;
}

// Wall time per epoch of trainlm (MATLAB defaults, no validation set) for `epochs` epochs from
// the same initial weights; best of two runs.
double TimeLmEpoch(NetworkObjective& objective, const Vector& x0, int epochs, int* done,
                   double* solves_per_epoch, double* cpu_per_epoch) {
  MinimizerOptions options;
  options.algorithm = Algorithm::kLevenbergMarquardt;
  options.stopping.max_epochs = epochs;
  options.stopping.max_fail = 0;
  options.stopping.min_gradient = 0.0;
  double best = 1e300;
  *cpu_per_epoch = 1e300;
  for (int run = 0; run < 2; ++run) {
    Vector x = x0;
    const double t = Now();
    const double c = CpuNow();
    const auto summary = propsense::train::Minimize(objective, options, &x);
    const double elapsed = Now() - t;
    if (summary.epochs > 0) {
      *cpu_per_epoch = std::min(*cpu_per_epoch, (CpuNow() - c) / summary.epochs);
    }
    *done = summary.epochs;
    // One cost evaluation per damped solve (trainlm tries mu until the cost falls), plus the start.
    *solves_per_epoch = static_cast<double>(summary.num_cost_evaluations - 1) /
                        std::max(1, summary.epochs);
    if (summary.epochs > 0) best = std::min(best, elapsed / summary.epochs);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> nets = {"2-10-1", "2-30-1", "16-50-1"};
  std::vector<std::string> rows_text = {"1000", "10000", "100000"};
  std::vector<std::string> scaling_text = {"10000", "100000", "1000000"};
  double seconds = 0.5;
  int epochs = 5;
  bool epoch = true;
  bool scaling = true;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--nets") {
      nets = Split(next());
    } else if (arg == "--rows") {
      rows_text = Split(next());
    } else if (arg == "--scaling-rows") {
      scaling_text = Split(next());
    } else if (arg == "--seconds") {
      seconds = std::stod(next());
    } else if (arg == "--epochs") {
      epochs = std::stoi(next());
    } else if (arg == "--no-epoch") {
      epoch = false;
    } else if (arg == "--no-scaling") {
      scaling = false;
    } else {
      std::fprintf(stderr, "unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  std::printf("# BLAS: %s; Eigen SIMD in this build: %s; network kernels: %s\n",
              propsense::train::NetworkObjectiveBlasName().c_str(),
              Eigen::SimdInstructionSetsInUse(),
              std::string(propsense::train::NetworkKernelName()).c_str());
  {
    std::ifstream load("/proc/loadavg");
    std::string l1;
    if (load >> l1) std::printf("# load average at start: %s (2 cores: above 1, 2-thread times suffer)\n", l1.c_str());
  }
  if (!propsense::train::NetworkObjectiveHasBlas()) {
    std::printf("# built without a BLAS (PROPSENSE_BLAS=OFF or OpenBLAS not found): the blas rows use the Eigen path\n");
  }

  std::printf("\nJ^T J + J^T e (one EvaluateNormalEquations), wall s; GFLOP/s: dsyrk's, P^2 per row\n");
  std::printf("%-8s %8s %5s %10s %10s %10s %10s %8s %8s %8s\n", "net", "rows", "P", "eigen",
              "dsyrk", "blas", "blas-2t", "GFLOP/s", "e/blas", "e/2t");
  for (const std::string& net : nets) {
    const NetworkSpec spec = ParseNet(net);
    for (const std::string& rt : rows_text) {
      const Eigen::Index rows = std::stol(rt);
      Matrix x_data;
      Matrix t_data;
      MakeData(spec.num_inputs, rows, &x_data, &t_data);
      Vector x;
      propsense::train::InitializeParameters(spec, InitializationOptions{}, &x);
      double times[kNumVariants] = {};
      double traces[kNumVariants] = {};
      for (int v = 0; v < kNumVariants; ++v) {
        NetworkObjective objective(spec, x_data, t_data, OptionsFor(kVariants[v]));
        times[v] = TimeNormalEquations(objective, x, seconds, &traces[v]);
      }
      const double p = static_cast<double>(x.size());
      std::printf("%-8s %8ld %5.0f %10.4g %10.4g %10.4g %10.4g %8.1f %8.2f %8.2f\n", net.c_str(),
                  static_cast<long>(rows), p, times[0], times[1], times[2], times[3],
                  p * p * static_cast<double>(rows) / times[1] * 1e-9, times[0] / times[2],
                  times[0] / times[3]);
      std::printf("RESULT kind=normal_equations net=%s rows=%ld eigen_s=%.6g dsyrk_s=%.6g "
                  "blas_s=%.6g blas2t_s=%.6g trace_rel_diff=%.3g\n",
                  net.c_str(), static_cast<long>(rows), times[0], times[1], times[2], times[3],
                  std::abs(traces[2] - traces[0]) / std::abs(traces[0]));
    }
  }

  if (epoch) {
    std::printf("\none trainlm epoch (%d epochs from the same start, MATLAB defaults), wall s per epoch; solves = damped solves (Eigen LLT, in levenberg_marquardt.cc) per epoch\n",
                epochs);
    std::printf("# cpu: process CPU time per epoch of the one-thread variants (robust to load)\n");
    std::printf("%-8s %8s %10s %10s %10s %10s %8s %8s %7s %10s %10s %8s\n", "net", "rows", "eigen",
                "dsyrk", "blas", "blas-2t", "e/blas", "e/2t", "solves", "cpu eigen", "cpu blas",
                "e/blas");
    for (const std::string& net : nets) {
      const NetworkSpec spec = ParseNet(net);
      for (const std::string& rt : rows_text) {
        const Eigen::Index rows = std::stol(rt);
        Matrix x_data;
        Matrix t_data;
        MakeData(spec.num_inputs, rows, &x_data, &t_data);
        Vector x;
        propsense::train::InitializeParameters(spec, InitializationOptions{}, &x);
        double times[kNumVariants] = {};
        int done[kNumVariants] = {};
        double solves = 0.0;
        double cpu[kNumVariants] = {};
        for (int v = 0; v < kNumVariants; ++v) {
          NetworkObjective objective(spec, x_data, t_data, OptionsFor(kVariants[v]));
          times[v] = TimeLmEpoch(objective, x, epochs, &done[v], &solves, &cpu[v]);
        }
        std::printf("%-8s %8ld %10.4g %10.4g %10.4g %10.4g %8.2f %8.2f %7.1f %10.4g %10.4g %8.2f\n",
                    net.c_str(), static_cast<long>(rows), times[0], times[1], times[2], times[3],
                    times[0] / times[2], times[0] / times[3], solves, cpu[0], cpu[2],
                    cpu[0] / cpu[2]);
        std::printf("RESULT kind=lm_epoch net=%s rows=%ld epochs=%d eigen_s=%.6g dsyrk_s=%.6g "
                    "blas_s=%.6g blas2t_s=%.6g solves_per_epoch=%.3g cpu_eigen_s=%.6g "
                    "cpu_blas_s=%.6g\n",
                    net.c_str(), static_cast<long>(rows), done[2], times[0], times[1], times[2],
                    times[3], solves, cpu[0], cpu[2]);
      }
    }
  }

  if (scaling) {
    std::printf("\nthread scaling of the normal equations (BLAS path), wall s; threshold %.3g work "
                "units per chunk\n", propsense::train::kMinWorkPerChunk);
    std::printf("# wall: best wall time; cpu: best critical-path CPU time (the slowest chunk's "
                "thread CPU time, what the wall time would be on an idle machine less the thread "
                "starts); ParallelFor start + join, 2 threads: best %.1f us\n", [] {
                  double best = 1e300;
                  for (int r = 0; r < 300; ++r) {
                    const double t = Now();
                    propsense::ParallelFor(2, 2, [](int) {});
                    best = std::min(best, Now() - t);
                  }
                  return best * 1e6;
                }());
    std::printf("%-8s %8s %10s %10s %8s %10s %10s %8s %7s\n", "net", "rows", "wall 1t", "wall 2t",
                "speedup", "cpu 1t", "cpu 2t", "speedup", "chunks");
    for (const std::string& net : {std::string("2-10-1"), std::string("2-30-1"),
                                   std::string("16-50-1")}) {
      const NetworkSpec spec = ParseNet(net);
      for (const std::string& rt : scaling_text) {
        const Eigen::Index rows = std::stol(rt);
        if (spec.num_inputs > 2 && rows > 100000) continue;  // 16-50-1: 25 s a call at 1M rows
        Matrix x_data;
        Matrix t_data;
        MakeData(spec.num_inputs, rows, &x_data, &t_data);
        Vector x;
        propsense::train::InitializeParameters(spec, InitializationOptions{}, &x);
        double times[2] = {0, 0};
        double cpu[2] = {0, 0};
        double trace = 0.0;
        int chunks = 1;
        for (int v = 0; v < 2; ++v) {
          NetworkObjective objective(spec, x_data, t_data, OptionsFor(kVariants[2 + v]));
          times[v] = TimeNormalEquations(objective, x, seconds, &trace, &cpu[v]);
          chunks = objective.last_chunks();
        }
        std::printf("%-8s %8ld %10.4g %10.4g %8.2f %10.4g %10.4g %8.2f %7d\n", net.c_str(),
                    static_cast<long>(rows), times[0], times[1], times[0] / times[1], cpu[0],
                    cpu[1], cpu[0] / cpu[1], chunks);
        std::printf("RESULT kind=ne_scaling net=%s rows=%ld t1_s=%.6g t2_s=%.6g cpu1_s=%.6g "
                    "cpu2_s=%.6g\n",
                    net.c_str(), static_cast<long>(rows), times[0], times[1], cpu[0], cpu[1]);
      }
    }
  }
  return 0;
}
