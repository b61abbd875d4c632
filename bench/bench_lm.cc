// Levenberg–Marquardt at scale: the normal equations J^T J, J^T e (NetworkObjective::
// EvaluateNormalEquations), the damped solve, and one trainlm epoch, by the plain Eigen path
// (rankUpdate on 64 KiB Jacobian slices, this build's Eigen SIMD, Eigen's LLT) and the BLAS path
// (dsyrk / dgemv on 2 MiB slices, LAPACK dpotrf/dpotrs where it pays), on 1 and 2 threads, all
// measured in the same run so the ratios compare like with like.
//
//   bench_lm [--nets 2-10-1,2-30-1,16-50-1] [--rows 1000,10000,100000] [--seconds 0.5]
//            [--epochs 5] [--epoch-rows 1000,10000] [--runs 2] [--variants LIST]
//            [--solve-sizes 41,121,160,...] [--scaling-rows 10000,100000,1000000]
//            [--no-normal-equations] [--no-solve] [--no-epoch] [--no-scaling] [--quick]
//
// --variants keeps some of eigen, dsyrk, blas-llt, blas, blas-2t (eigen, the baseline of every
// ratio, always runs). --quick: 16-50-1 at 10 000 rows only, 3 epochs, one run, no scaling
// (about 15 s on the idle machine). The trainlm epoch at 100 000 rows is about 9 s an epoch on
// the Eigen path: ask for it with --epoch-rows 100000.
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
// The damped solver itself (internal to libtrain: bench_lm alone has libtrain/src on its path).
#include "internal/damped_solve.h"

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
  bool lapack;  // trainlm's damped solve through LAPACK where it pays (LevenbergMarquardtOptions)
  bool in_normal_equations;  // measured in the J^T J table (blas-llt's J^T J is blas's)
  bool in_epoch;             // measured in the trainlm epoch table by default
};
// "eigen" is the plain-Eigen path exactly (Jacobian slices of 64 KiB, rankUpdate, Eigen's LLT,
// one thread); "dsyrk" the BLAS path without the first-layer pair products; "blas-llt" the BLAS
// normal equations with Eigen's LLT (the BLAS path before the LAPACK solve); "blas" and
// "blas-2t" the default BLAS path (pairs and LAPACK where they pay) on 1 and 2 threads.
const Variant kVariants[] = {
    {"eigen", false, 1, false, false, true, true}, {"dsyrk", true, 1, false, true, true, false},
    {"blas-llt", true, 1, true, false, false, true}, {"blas", true, 1, true, true, true, true},
    {"blas-2t", true, 2, true, true, true, true}};
constexpr int kNumVariants = 5;
constexpr int kEigen = 0;
constexpr int kBlasLlt = 2;
constexpr int kBlas = 3;
constexpr int kBlas2t = 4;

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

struct EpochTimes {
  double wall = 1e300;  // wall s per epoch, the start included (best run)
  double cpu = 1e300;   // process CPU s per epoch, the start included (best run)
  double start_wall = 1e300;  // wall s of the start alone (a 0-epoch run: cost + J^T J)
  double start_cpu = 1e300;
  int epochs = 0;
  double solves = 0.0;  // damped solves per epoch
  // The epoch without the start: (run - start) / epochs.
  double EpochWall() const { return (wall * epochs - start_wall) / std::max(1, epochs); }
  double EpochCpu() const { return (cpu * epochs - start_cpu) / std::max(1, epochs); }
};

// trainlm (MATLAB defaults, no validation set) for `epochs` epochs from the same initial
// weights, the best of `runs` runs, and the start alone (max_epochs 0) as often.
EpochTimes TimeLmEpoch(NetworkObjective& objective, const Vector& x0, int epochs, int runs,
                       bool lapack) {
  MinimizerOptions options;
  options.algorithm = Algorithm::kLevenbergMarquardt;
  options.levenberg_marquardt.use_lapack = lapack;
  options.stopping.max_fail = 0;
  options.stopping.min_gradient = 0.0;
  EpochTimes times;
  for (int run = 0; run < runs; ++run) {
    for (const int max_epochs : {0, epochs}) {
      options.stopping.max_epochs = max_epochs;
      Vector x = x0;
      const double t = Now();
      const double c = CpuNow();
      const auto summary = propsense::train::Minimize(objective, options, &x);
      const double wall = Now() - t;
      const double cpu = CpuNow() - c;
      if (max_epochs == 0) {
        times.start_wall = std::min(times.start_wall, wall);
        times.start_cpu = std::min(times.start_cpu, cpu);
        continue;
      }
      times.epochs = summary.epochs;
      if (summary.epochs == 0) continue;
      times.wall = std::min(times.wall, wall / summary.epochs);
      times.cpu = std::min(times.cpu, cpu / summary.epochs);
      // One cost evaluation per damped solve (trainlm tries mu until the cost falls), plus the
      // start.
      times.solves = static_cast<double>(summary.num_cost_evaluations - 1) / summary.epochs;
    }
  }
  return times;
}

// Best wall time of one damped solve and one trace of the damped inverse of an n x n SPD
// system (a J^T J-like Gram matrix) by the given factorisation; *residual the relative residual
// |(A + d I) x + b| / |b| of the solve.
void TimeDampedSolve(Eigen::Index n, propsense::train::internal::DampedFactorisation kind,
                     double seconds, double* solve_s, double* trace_s, double* residual,
                     double* trace) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  Matrix j(2 * n, n);
  for (Eigen::Index c = 0; c < n; ++c) {
    for (Eigen::Index r = 0; r < 2 * n; ++r) j(r, c) = normal(rng);
  }
  const Matrix a = j.transpose() * j / static_cast<double>(2 * n);
  Vector b(n);
  for (Eigen::Index r = 0; r < n; ++r) b(r) = normal(rng);
  const double damping = 1e-3;
  propsense::train::internal::DampedSolver solver(n, kind);
  Vector step(n);
  for (int which = 0; which < 2; ++which) {
    double best = 1e300;
    const double start = Now();
    int runs = 0;
    while (runs < 3 || (Now() - start < seconds && runs < 2000)) {
      const double t = Now();
      if (which == 0) {
        solver.Solve(a, 1.0, damping, b, &step);
      } else {
        *trace = solver.TraceOfDampedInverse(a, 1.0, damping);
      }
      best = std::min(best, Now() - t);
      ++runs;
    }
    (which == 0 ? *solve_s : *trace_s) = best;
  }
  Vector r = a * step + damping * step + b;
  *residual = r.norm() / b.norm();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> nets = {"2-10-1", "2-30-1", "16-50-1"};
  std::vector<std::string> rows_text = {"1000", "10000", "100000"};
  std::vector<std::string> scaling_text = {"10000", "100000", "1000000"};
  std::vector<std::string> epoch_rows_text = {"1000", "10000"};
  std::vector<std::string> solve_text = {"41", "61", "81", "121", "160", "201", "301", "451", "901"};
  bool variant_on[kNumVariants];
  bool variants_given = false;
  double seconds = 0.5;
  int epochs = 5;
  int runs = 2;
  bool normal_equations = true;
  bool solve = true;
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
    } else if (arg == "--epoch-rows") {
      epoch_rows_text = Split(next());
    } else if (arg == "--runs") {
      runs = std::max(1, std::stoi(next()));
    } else if (arg == "--solve-sizes") {
      solve_text = Split(next());
    } else if (arg == "--variants") {
      const std::vector<std::string> names = Split(next());
      variants_given = true;
      for (int v = 0; v < kNumVariants; ++v) {
        variant_on[v] = v == kEigen ||
                        std::find(names.begin(), names.end(), kVariants[v].name) != names.end();
      }
      for (const std::string& name : names) {
        if (std::none_of(std::begin(kVariants), std::end(kVariants),
                         [&](const Variant& v) { return name == v.name; })) {
          std::fprintf(stderr, "unknown variant %s (eigen, dsyrk, blas-llt, blas, blas-2t)\n",
                       name.c_str());
          return 2;
        }
      }
    } else if (arg == "--quick") {
      nets = {"16-50-1"};
      rows_text = {"10000"};
      epoch_rows_text = {"10000"};
      solve_text = {"121", "160", "901"};
      epochs = 3;
      runs = 1;
      seconds = 0.3;
      scaling = false;
    } else if (arg == "--no-normal-equations") {
      normal_equations = false;
    } else if (arg == "--no-solve") {
      solve = false;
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

  if (!variants_given) {
    for (int v = 0; v < kNumVariants; ++v) variant_on[v] = true;
  }
  // "-" for a variant not measured; a ratio against it is "-" too.
  const auto cell = [](double value, const char* format) {
    char out[32] = "-";
    if (value > 0.0 && value < 1e299) std::snprintf(out, sizeof out, format, value);
    return std::string(out);
  };
  const auto ratio = [](double base, double value) {
    return value > 0.0 && value < 1e299 ? base / value : -1.0;
  };

  if (normal_equations) {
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
        double times[kNumVariants];
        double traces[kNumVariants];
        for (int v = 0; v < kNumVariants; ++v) {
          times[v] = traces[v] = 1e300;
          if (!variant_on[v] || !kVariants[v].in_normal_equations) continue;
          NetworkObjective objective(spec, x_data, t_data, OptionsFor(kVariants[v]));
          times[v] = TimeNormalEquations(objective, x, seconds, &traces[v]);
        }
        const double p = static_cast<double>(x.size());
        std::printf("%-8s %8ld %5.0f %10s %10s %10s %10s %8s %8s %8s\n", net.c_str(),
                    static_cast<long>(rows), p, cell(times[kEigen], "%.4g").c_str(),
                    cell(times[1], "%.4g").c_str(), cell(times[kBlas], "%.4g").c_str(),
                    cell(times[kBlas2t], "%.4g").c_str(),
                    cell(p * p * static_cast<double>(rows) / times[1] * 1e-9, "%.1f").c_str(),
                    cell(ratio(times[kEigen], times[kBlas]), "%.2f").c_str(),
                    cell(ratio(times[kEigen], times[kBlas2t]), "%.2f").c_str());
        std::printf("RESULT kind=normal_equations net=%s rows=%ld eigen_s=%.6g dsyrk_s=%.6g "
                    "blas_s=%.6g blas2t_s=%.6g trace_rel_diff=%.3g\n",
                    net.c_str(), static_cast<long>(rows), times[kEigen], times[1], times[kBlas],
                    times[kBlas2t],
                    std::abs(traces[kBlas] - traces[kEigen]) / std::abs(traces[kEigen]));
      }
    }
  }

  if (solve) {
    namespace internal = propsense::train::internal;
    std::printf("\ndamped solve (A + d I) x = -b and tr((A + d I)^{-1}), n unknowns, wall s (best); "
                "trainlm uses LAPACK from n = %ld%s\n",
                static_cast<long>(internal::kLapackMinUnknowns),
                internal::DampedSolverHasLapack() ? "" : " (not in this build: no LAPACK)");
    std::printf("%6s %10s %10s %8s %10s %10s %8s %10s %10s\n", "n", "llt", "potrf", "llt/pot",
                "trace llt", "trace pot", "llt/pot", "resid llt", "resid pot");
    for (const std::string& nt : solve_text) {
      const Eigen::Index n = std::stol(nt);
      double solve_s[2] = {};
      double trace_s[2] = {};
      double residual[2] = {};
      double trace[2] = {};
      TimeDampedSolve(n, internal::DampedFactorisation::kEigenLlt, seconds / 4, &solve_s[0],
                      &trace_s[0], &residual[0], &trace[0]);
      TimeDampedSolve(n, internal::DampedFactorisation::kLapackPotrf, seconds / 4, &solve_s[1],
                      &trace_s[1], &residual[1], &trace[1]);
      std::printf("%6ld %10.4g %10.4g %8.2f %10.4g %10.4g %8.2f %10.2g %10.2g\n",
                  static_cast<long>(n), solve_s[0], solve_s[1], solve_s[0] / solve_s[1],
                  trace_s[0], trace_s[1], trace_s[0] / trace_s[1], residual[0], residual[1]);
      std::printf("RESULT kind=damped_solve n=%ld llt_s=%.6g potrf_s=%.6g trace_llt_s=%.6g "
                  "trace_potrf_s=%.6g trace_rel_diff=%.3g\n",
                  static_cast<long>(n), solve_s[0], solve_s[1], trace_s[0], trace_s[1],
                  std::abs(trace[1] - trace[0]) / std::abs(trace[0]));
    }
  }

  if (epoch) {
    std::printf("\none trainlm epoch (%d epochs from the same start, MATLAB defaults, best of %d "
                "runs); solves = damped solves per epoch\n", epochs, runs);
    std::printf("# with start: (cost + J^T J at the start + %d epochs) / %d, as bench_lm reported "
                "before; epoch: the start (a 0-epoch run) taken off. wall: wall s; cpu: process "
                "CPU s of the one-thread variants (robust to load)\n", epochs, epochs);
    std::printf("# blas-llt: BLAS normal equations, Eigen LLT solve (the BLAS path before LAPACK); "
                "blas: with the LAPACK solve where it pays\n");
    std::printf("%-8s %8s %-10s %10s %10s %8s %10s %10s %8s %7s\n", "net", "rows", "variant",
                "wall+start", "wall epoch", "e/this", "cpu+start", "cpu epoch", "e/this",
                "solves");
    for (const std::string& net : nets) {
      const NetworkSpec spec = ParseNet(net);
      for (const std::string& rt : epoch_rows_text) {
        const Eigen::Index rows = std::stol(rt);
        Matrix x_data;
        Matrix t_data;
        MakeData(spec.num_inputs, rows, &x_data, &t_data);
        Vector x;
        propsense::train::InitializeParameters(spec, InitializationOptions{}, &x);
        EpochTimes times[kNumVariants];
        for (int v = 0; v < kNumVariants; ++v) {
          const bool wanted = variants_given ? variant_on[v] : kVariants[v].in_epoch;
          if (!wanted) continue;
          NetworkObjective objective(spec, x_data, t_data, OptionsFor(kVariants[v]));
          times[v] = TimeLmEpoch(objective, x, epochs, runs, kVariants[v].lapack);
          const EpochTimes& t = times[v];
          const EpochTimes& e = times[kEigen];
          const bool one_thread = kVariants[v].threads == 1;
          std::printf("%-8s %8ld %-10s %10.4g %10.4g %8.2f %10s %10s %8s %7.1f\n", net.c_str(),
                      static_cast<long>(rows), kVariants[v].name, t.wall, t.EpochWall(),
                      e.EpochWall() / t.EpochWall(),
                      cell(one_thread ? t.cpu : -1.0, "%.4g").c_str(),
                      cell(one_thread ? t.EpochCpu() : -1.0, "%.4g").c_str(),
                      cell(one_thread ? ratio(e.EpochCpu(), t.EpochCpu()) : -1.0, "%.2f")
                          .c_str(),
                      t.solves);
          std::printf("RESULT kind=lm_epoch net=%s rows=%ld variant=%s epochs=%d "
                      "wall_with_start_s=%.6g wall_epoch_s=%.6g cpu_with_start_s=%.6g "
                      "cpu_epoch_s=%.6g solves_per_epoch=%.3g\n",
                      net.c_str(), static_cast<long>(rows), kVariants[v].name, t.epochs, t.wall,
                      t.EpochWall(), t.cpu, t.EpochCpu(), t.solves);
        }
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
          NetworkObjective objective(spec, x_data, t_data, OptionsFor(kVariants[kBlas + v]));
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
