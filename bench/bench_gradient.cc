// Full-batch gradient throughput of the network objective (the trainers' hot path), one thread,
// and its scaling over threads inside one evaluation.
//
//   bench_gradient [--rows 1000,10000,100000] [--hidden 10,30] [--seconds 1.0] [--block N]
//                  [--linear-growth] [--threads 2] [--scaling-rows 10000,100000,1000000]
//
// For each 2-H-1 tansig/purelin net and row count it prints samples x epochs per second of
// NetworkObjective::Evaluate(x, &cost, &gradient), the useful GEMM flop rate and its fraction of
// the attainable rate measured in the same run by a GEMM probe (Eigen 384^3 dgemm, as this
// library is built) and by an FMA-throughput probe (the core's peak). Lines starting
// with "RESULT" are parsed by scripts/bench_peers.py. --linear-growth adds the cost per epoch
// and row for 1k..1M rows of the 2-10-1 net (should stay within 20 %). --threads N adds the
// thread scaling: wall-clock samples per second on 1 and N threads (NetworkObjectiveOptions::
// threads, the threshold set to 0 so that N chunks are used) and the chunk count the default
// threshold would choose; wall time, because CPU time adds the threads' times up.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "propsense/train/activation.h"
#include "propsense/train/network.h"
#include "propsense/train/network_objective.h"

namespace {

using propsense::train::InitializationOptions;
using propsense::train::Matrix;
using propsense::train::NetworkObjective;
using propsense::train::NetworkObjectiveOptions;
using propsense::train::NetworkSpec;
using propsense::train::Vector;
// Timing uses the process CPU clock: the benchmark machine may be shared, and CPU time does not
// count the time the process waits descheduled (every peer is timed the same way).
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
};

double Seconds(Clock::time_point start) { return Clock::now() - start; }

std::vector<long> ParseList(const std::string& text) {
  std::vector<long> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(std::stol(item));
  return values;
}

// Attainable double-precision flop rate of this machine for this build: a square Eigen GEMM.
double GemmProbeFlops(double seconds) {
  const Eigen::Index n = 384;
  Matrix a = Matrix::Random(n, n);
  Matrix b = Matrix::Random(n, n);
  Matrix c = Matrix::Zero(n, n);
  double best = 0.0;
  const Clock::time_point start = Clock::now();
  while (Seconds(start) < seconds) {
    const Clock::time_point t = Clock::now();
    c.noalias() += a * b;
    best = std::max(best, 2.0 * n * n * n / Seconds(t));
  }
  if (c(0, 0) == 12345.678) std::printf("#");
  return best;
}

// Peak FMA rate of one core: 12 independent vector FMA chains (enough to cover FMA latency).
#define PROPSENSE_FMA_CHAINS(NAME, TARGET, WIDTH)                           \
  __attribute__((target(TARGET))) double NAME(long iterations) {             \
    typedef double V __attribute__((vector_size(WIDTH * 8)));                \
    V acc[12];                                                               \
    for (int i = 0; i < 12; ++i) acc[i] = V{} + (1.0 + 1e-3 * i);            \
    const V a = V{} + 0.999999;                                              \
    const V b = V{} + 1e-7;                                                  \
    for (long it = 0; it < iterations; ++it) {                               \
      for (int i = 0; i < 12; ++i) acc[i] = acc[i] * a + b;                  \
    }                                                                        \
    double sum = 0.0;                                                        \
    for (int i = 0; i < 12; ++i) sum += acc[i][0];                           \
    return sum;                                                              \
  }
PROPSENSE_FMA_CHAINS(Fma512, "avx512f", 8)
PROPSENSE_FMA_CHAINS(Fma256, "avx2,fma", 4)
PROPSENSE_FMA_CHAINS(Fma128, "sse2", 2)
#undef PROPSENSE_FMA_CHAINS

double FmaPeakFlops(double seconds, const char** isa) {
  __builtin_cpu_init();
  double (*kernel)(long) = Fma128;
  int width = 2;
  *isa = "sse2 (no fma)";
  if (__builtin_cpu_supports("avx512f")) {
    kernel = Fma512;
    width = 8;
    *isa = "avx512f fma";
  } else if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    kernel = Fma256;
    width = 4;
    *isa = "avx2 fma";
  }
  double best = 0.0;
  double sink = 0.0;
  const long iterations = 2000000;
  const Clock::time_point start = Clock::now();
  while (Seconds(start) < seconds) {
    const Clock::time_point t = Clock::now();
    sink += kernel(iterations);
    best = std::max(best, 2.0 * 12 * width * iterations / Seconds(t));
  }
  if (sink == 0.123) std::printf("#");
  return best;
}

// Synthetic smooth regression data: y = sin(2 x1) cos(x2), inputs uniform in [-1, 1].
void MakeData(Eigen::Index rows, Matrix* inputs, Matrix* targets) {
  std::mt19937_64 rng(2024);
  inputs->resize(2, rows);
  targets->resize(1, rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double x1 = -1.0 + 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double x2 = -1.0 + 2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    (*inputs)(0, i) = x1;
    (*inputs)(1, i) = x2;
    (*targets)(0, i) = std::sin(2.0 * x1) * std::cos(x2);
  }
}

struct Measurement {
  double samples_per_second = 0.0;
  double seconds_per_epoch = 0.0;
  double flops_per_sample = 0.0;
};

Measurement Measure(int hidden, Eigen::Index rows, double seconds, long block) {
  NetworkSpec spec;
  spec.num_inputs = 2;
  spec.hidden_sizes = {hidden};
  spec.num_outputs = 1;
  Matrix inputs;
  Matrix targets;
  MakeData(rows, &inputs, &targets);
  NetworkObjective objective(spec, inputs, targets);
  if (block > 0) objective.set_block_size(block);
  Vector x;
  propsense::train::InitializeParameters(spec, InitializationOptions{}, &x);
  Vector gradient(x.size());
  double cost = 0.0;
  objective.Evaluate(x, &cost, &gradient);  // warm-up
  // Best of several timed batches (the machine is shared): each batch runs >= 0.02 s.
  double best_epoch = 1e300;
  const Clock::time_point start = Clock::now();
  while (Seconds(start) < seconds) {
    const Clock::time_point t = Clock::now();
    long epochs = 0;
    do {
      objective.Evaluate(x, &cost, &gradient);
      ++epochs;
    } while (Seconds(t) < 0.02);
    best_epoch = std::min(best_epoch, Seconds(t) / static_cast<double>(epochs));
  }
  if (!std::isfinite(cost)) std::printf("# non-finite cost\n");
  Measurement m;
  m.seconds_per_epoch = best_epoch;
  m.samples_per_second = static_cast<double>(rows) / best_epoch;
  // Useful GEMM flops per sample: forward W x (2 H n_in + 2 H), weight gradients (same),
  // back-propagated hidden delta (2 H).
  m.flops_per_sample = 2.0 * (2.0 * hidden * 2 + 2.0 * hidden) + 2.0 * hidden;
  return m;
}

double WallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Best wall time of one Evaluate(x, &cost, &gradient) on `threads` threads; *chunks gets the
// chunk count the default threshold would choose for that many threads.
double WallEpoch(int hidden, Eigen::Index rows, int threads, double seconds, int* chunks,
                 double* critical) {
  NetworkSpec spec;
  spec.num_inputs = 2;
  spec.hidden_sizes = {hidden};
  spec.num_outputs = 1;
  Matrix inputs;
  Matrix targets;
  MakeData(rows, &inputs, &targets);
  Vector x;
  propsense::train::InitializeParameters(spec, InitializationOptions{}, &x);
  Vector gradient(x.size());
  double cost = 0.0;
  {
    NetworkObjectiveOptions automatic;
    automatic.threads = threads;
    NetworkObjective objective(spec, inputs, targets, automatic);
    objective.Evaluate(x, &cost, &gradient);
    *chunks = objective.last_chunks();
  }
  NetworkObjectiveOptions options;
  options.threads = threads;
  options.min_work_per_chunk = 0.0;
  NetworkObjective objective(spec, inputs, targets, options);
  objective.Evaluate(x, &cost, &gradient);  // warm-up
  double best = 1e300;
  *critical = 1e300;
  const double start = WallNow();
  int runs = 0;
  while (runs < 3 || WallNow() - start < seconds) {
    const double t = WallNow();
    objective.Evaluate(x, &cost, &gradient);
    best = std::min(best, WallNow() - t);
    *critical = std::min(*critical, objective.last_critical_path_cpu_seconds());
    ++runs;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> rows = {1000, 10000, 100000};
  std::vector<long> hidden = {10, 30};
  double seconds = 1.0;
  bool linear_growth = false;
  long block = 0;
  int threads = 0;
  std::vector<long> scaling_rows = {10000, 100000, 1000000};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--rows") {
      rows = ParseList(next());
    } else if (arg == "--hidden") {
      hidden = ParseList(next());
    } else if (arg == "--seconds") {
      seconds = std::stod(next());
    } else if (arg == "--block") {
      block = std::stol(next());
    } else if (arg == "--threads") {
      threads = std::stoi(next());
    } else if (arg == "--scaling-rows") {
      scaling_rows = ParseList(next());
    } else if (arg == "--linear-growth") {
      linear_growth = true;
    } else {
      std::fprintf(stderr, "unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  Eigen::setNbThreads(1);
  const double probe_seconds = std::max(0.3, seconds / 2);
  const double peak = GemmProbeFlops(probe_seconds);
  const char* fma_isa = "";
  const double fma_peak = FmaPeakFlops(probe_seconds, &fma_isa);
  std::printf("# network kernels: %s (tanh: %s); Eigen SIMD in this build: %s\n",
              std::string(propsense::train::NetworkKernelName()).c_str(),
              std::string(propsense::train::FastTanhKernelName()).c_str(),
              Eigen::SimdInstructionSetsInUse());
  std::printf("# GEMM probe (Eigen 384^3 dgemm, this build, 1 thread): %.2f GFLOP/s\n", peak * 1e-9);
  std::printf("# FMA peak probe (%s, 1 core): %.2f GFLOP/s\n", fma_isa, fma_peak * 1e-9);
  std::printf("RESULT impl=gemm_probe gflops=%.4f\n", peak * 1e-9);
  std::printf("RESULT impl=fma_peak gflops=%.4f\n", fma_peak * 1e-9);
  std::printf("%-8s %9s %16s %10s %9s %10s %9s\n", "net", "rows", "samples*epoch/s", "ns/sample",
              "GFLOP/s", "of GEMM", "of peak");
  for (long h : hidden) {
    for (long n : rows) {
      const Measurement m = Measure(static_cast<int>(h), n, seconds, block);
      const double flops = m.samples_per_second * m.flops_per_sample;
      std::printf("2-%ld-1   %9ld %16.4g %10.2f %9.2f %9.1f%% %8.1f%%\n", h, n,
                  m.samples_per_second, 1e9 / m.samples_per_second, flops * 1e-9,
                  100.0 * flops / peak, 100.0 * flops / fma_peak);
      std::printf("RESULT impl=propsense net=2-%ld-1 rows=%ld samples_per_s=%.6g\n", h, n,
                  m.samples_per_second);
    }
  }
  if (linear_growth) {
    std::printf("# linear growth, 2-10-1: cost per epoch and row\n");
    double first = 0.0;
    double worst = 0.0;
    for (long n : {1000L, 10000L, 100000L, 1000000L}) {
      const Measurement m = Measure(10, n, seconds, block);
      const double per_row = m.seconds_per_epoch / static_cast<double>(n);
      if (first == 0.0) first = per_row;
      worst = std::max(worst, std::abs(per_row / first - 1.0));
      std::printf("rows %8ld  epoch %.4g s  per row %.3f ns  (x%.3f of 1k)\n", n,
                  m.seconds_per_epoch, per_row * 1e9, per_row / first);
    }
    std::printf("# largest deviation from the 1k per-row cost: %.1f %%\n", 100.0 * worst);
  }
  if (threads > 1) {
    std::printf("# thread scaling of one gradient evaluation (wall clock, best of repeats; load "
                "average at start: %s)\n", [] {
                  static char text[32] = "?";
                  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
                    if (std::fscanf(f, "%31s", text) != 1) text[0] = '?';
                    std::fclose(f);
                  }
                  return text;
                }());
    {
      // What a chunk must outweigh: starting and joining threads - 1 threads (empty jobs).
      double best = 1e300;
      double sum = 0.0;
      const int repeats = 500;
      for (int r = 0; r < repeats; ++r) {
        const double t = WallNow();
        propsense::ParallelFor(threads, threads, [](int) {});
        best = std::min(best, WallNow() - t);
        sum += WallNow() - t;
      }
      std::printf("# thread start + join (ParallelFor, %d threads, empty jobs): best %.1f us, mean "
                  "%.1f us; threshold %.3g work units per chunk\n",
                  threads, best * 1e6, sum / repeats * 1e6, propsense::train::kMinWorkPerChunk);
    }
    std::printf("# wall: best wall time; cpu: best critical-path CPU time (the slowest chunk's "
                "thread CPU time: the wall time on an idle machine, less the thread starts)\n");
    std::printf("%-8s %9s %10s %10s %8s %10s %10s %8s %14s\n", "net", "rows", "wall 1t",
                "wall Nt", "speedup", "cpu 1t", "cpu Nt", "speedup", "default chunks");
    for (long h : hidden) {
      for (long n : scaling_rows) {
        int chunks = 1;
        int ignored = 1;
        double c1 = 0.0;
        double cn = 0.0;
        const double t1 = WallEpoch(static_cast<int>(h), n, 1, seconds, &ignored, &c1);
        const double tn = WallEpoch(static_cast<int>(h), n, threads, seconds, &chunks, &cn);
        std::printf("2-%ld-1   %9ld %10.4g %10.4g %8.2f %10.4g %10.4g %8.2f %14d\n", h, n, t1,
                    tn, t1 / tn, c1, cn, c1 / cn, chunks);
        std::printf("RESULT impl=propsense-threads net=2-%ld-1 rows=%ld threads=%d t1_s=%.6g "
                    "tn_s=%.6g speedup=%.4g cpu1_s=%.6g cpun_s=%.6g cpu_speedup=%.4g\n",
                    h, n, threads, t1, tn, t1 / tn, c1, cn, c1 / cn);
      }
    }
  }
  return 0;
}
