#pragma once
// The mean-squared-error objective of a feed-forward network on a fixed data set.
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "propsense/train/network.h"
#include "propsense/train/objective.h"
#include "propsense/train/parallel.h"

namespace propsense::train {

// Below this many work units per chunk one more thread costs more than it saves. Work units per
// sample: P for Evaluate (about 0.6 ns each with the AVX2 kernels), P^2 / 10 + 2 P for the normal
// equations (about 0.2-0.5 ns each). A thread start and join costs 26 us at best and about
// 115 us on a loaded machine (bench/bench_gradient --threads prints it), so a chunk carries at
// least 0.5 ms of work: 1e6 units, i.e. 24 000 rows of a 2-10-1 net (see README, performance).
inline constexpr double kMinWorkPerChunk = 1.0e6;

// How one objective evaluates: threads inside one evaluation and the linear-algebra back end of
// the normal equations.
struct NetworkObjectiveOptions {
  // MATLAB performParam.regularization, in [0, 1].
  double regularization = 0.0;
  // Threads inside one Evaluate / EvaluateNormalEquations call (the samples are split into this
  // many fixed contiguous chunks, each reduced in chunk order: the same count gives the same
  // bits, whether or not every thread could be started). 1 = the calling thread only; 0 = the
  // hardware's thread count. Fewer chunks are used when a chunk would carry less work than a
  // thread start costs (kMinWorkPerChunk; a function of the problem's size only, so the result
  // still depends only on the count asked for and the problem).
  int threads = 1;
  // J^T J and J^T e through the BLAS (dsyrk / dgemv on blocks of samples) when the library was
  // built with it (NetworkObjectiveHasBlas()); false = the Eigen rankUpdate path.
  bool use_blas = true;
  // BLAS path: the first layer's block of J^T J from products of pairs (see the class comment).
  // kAuto: when the multiply-adds it saves outweigh forming the pair products (64 per delta pair
  // and output, measured by bench/bench_lm: 16-50-1 and 16-10-1 qualify, 2-H-1 nets do not);
  // kNever: dsyrk over all of J; kAlways: for tests.
  enum class FirstLayerPairs { kAuto, kNever, kAlways };
  FirstLayerPairs first_layer_pairs = FirstLayerPairs::kAuto;
  // The chunk threshold above (0 = always the requested count: for tests).
  double min_work_per_chunk = kMinWorkPerChunk;
  // Replaceable for tests (a thread that cannot start leaves its chunk to the others).
  ThreadStarter start_thread = StartStdThread;
};

// MSE objective of a network on a fixed data set (samples as columns, already scaled).
//   cost = (1 - r) * mean((y - t)^2) + r * mean(w^2)   (MATLAB performParam.regularization = r)
// where the first mean runs over all outputs x samples (m = num_residuals()) and the second over
// all P parameters (weights, biases and shortcuts, as MATLAB's getwb).
//
// Normal equations with regularisation: the cost is written as (1/m) * sum of m + P squared
// residuals, r_i = sqrt(1 - r) (y_i - t_i) and r_{m+j} = sqrt(r m / P) w_j, so that
//   sum_squared_residuals = (1 - r) sum e^2 + (r m / P) sum w^2,
//   jt_r = (1 - r) J_e^T e + (r m / P) w,   jt_j = (1 - r) J_e^T J_e + (r m / P) I,
// and always cost == sum_squared_residuals / m and gradient == (2 / m) jt_r. With r = 0 these are
// the plain unscaled sums of objective.h. J^T J is accumulated block by block of samples
// (an (outputs * block) x P Jacobian slice at a time), never the full m x P Jacobian.
//
// Performance: samples are processed in cache-sized blocks; inside a block values are stored
// neuron by neuron so that SIMD kernels (SSE2 / AVX2+FMA / AVX-512F, chosen at start-up; see
// NetworkKernelName) run across samples. The normal equations are accumulated from Jacobian
// slices of about 2 MiB with the BLAS's dsyrk / dgemv (OpenBLAS, which dispatches on the CPU at
// run time and is told to use one thread, so that our own fixed-order chunk reduction decides the
// bits), or with Eigen's rankUpdate on slices of 64 KiB. bench/bench_gradient and bench/bench_lm
// measure it. On the BLAS path the first layer's block is formed with half the multiply-adds: its
// Jacobian columns are delta_j(s) x_i(s) (x_{n_in} = 1 for the bias), so that
//   sum_s,k J(s,k; j,i) J(s,k; j',i') = sum_s [sum_k delta_kj delta_kj'](s) [x_i x_i'](s),
// one GEMM between the H(H+1)/2 products of delta pairs and the (n_in+1)(n_in+2)/2 products of
// input pairs (the mixed-product rule (x (x) d)(x' (x) d')^T = x x'^T (x) d d'^T of the Kronecker
// product, Magnus & Neudecker, Matrix Differential Calculus, 3rd ed., sec. 2.2, applied per
// sample and exactly; K-FAC, Martens & Grosse, ICML 2015, approximates the same block by
// factoring the expectation). Not thread-safe: one objective per thread (the workspace is per object); with
// options.threads > 1 the object runs its own threads inside each call.
//
// The workspace is sized once at construction; Evaluate, EvaluateNormalEquations and
// EvaluateSample allocate nothing (tests/train_nomalloc proves it) provided the output vectors and
// matrices already have the right size.
class NetworkObjective final : public LeastSquaresFunction {
 public:
  // Throws InputError when the spec is invalid, the data shapes disagree with it or with each
  // other, there are no samples, or r is outside [0, 1].
  NetworkObjective(const NetworkSpec& spec, Matrix inputs, Matrix targets,
                   double regularization = 0.0);
  // Also throws InputError when options.threads is negative.
  NetworkObjective(const NetworkSpec& spec, Matrix inputs, Matrix targets,
                   const NetworkObjectiveOptions& options);
  Eigen::Index num_parameters() const override;
  Eigen::Index num_residuals() const override;  // outputs x samples
  // gradient may be null (forward pass only).
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override;
  bool EvaluateNormalEquations(const Eigen::Ref<const Vector>& x, double* sum_squared_residuals,
                               Vector* jt_r, Matrix* jt_j) override;
  // Gradient of one sample's squared error (for incremental / on-line back-propagation):
  //   cost = (1 - r) * mean_k (y_k - t_k)^2 + r * mean(w^2)   for that sample alone,
  // so the mean of EvaluateSample over all samples equals Evaluate. gradient may be null.
  bool EvaluateSample(const Eigen::Ref<const Vector>& x, Eigen::Index sample, double* cost,
                      Vector* gradient);
  Eigen::Index num_samples() const;
  const Matrix& inputs() const;
  const Matrix& targets() const;

  // Added by the owner.
  const NetworkSpec& spec() const { return spec_; }
  double regularization() const { return regularization_; }
  // mean((y - t)^2) (without regularisation) of the last Evaluate / EvaluateNormalEquations call.
  double last_mse() const { return last_mse_; }
  // Samples per block of the batched passes (chosen at construction from the layer widths).
  Eigen::Index block_size() const { return block_size_; }
  // Re-sizes the workspace for blocks of `samples` columns (>= 1; capped at num_samples()).
  // Allocates; for tests and tuning, never needed for correctness.
  void set_block_size(Eigen::Index samples);
  // Samples per Jacobian slice of the normal equations (>= 1; chosen at construction from the
  // back end and P). Allocates; for benchmarks and tests.
  void set_jacobian_block_size(Eigen::Index samples);
  Eigen::Index jacobian_block_size() const { return jacobian_block_size_; }
  // Threads inside one evaluation (see NetworkObjectiveOptions::threads). Allocates.
  void set_threads(int threads);
  // The chunks (threads) the last evaluation used, and whether a thread start failed in it.
  int last_chunks() const { return last_chunks_; }
  bool last_thread_start_failed() const { return last_thread_start_failed_; }
  // The largest CPU time one chunk took in the last evaluation (its thread's CPU clock): the
  // critical path, which is the evaluation's wall time on an otherwise idle machine (plus the
  // thread starts). For benchmarks on shared machines, where wall time measures the load.
  double last_critical_path_cpu_seconds() const { return last_critical_path_cpu_seconds_; }
  // Whether the normal equations go through the BLAS (options.use_blas and built with it).
  bool uses_blas() const { return use_blas_; }
  // Whether the first layer's J^T J block comes from the pair products.
  bool uses_first_layer_pairs() const { return first_layer_pairs_; }
  // The residual vector whose Jacobian the normal equations describe: (1 - r)^(1/2) (y - t) in
  // sample-major order (outputs of sample 0, then sample 1, ...), followed, when r > 0, by the
  // P pseudo-residuals (r m / P)^(1/2) w. For checks and tests; allocates.
  void Residuals(const Eigen::Ref<const Vector>& x, Vector* residuals) const;

 private:
  // One chunk's workspace (sized once; the normal-equation accumulators of chunks > 0 on their
  // first use). Block values are stored neuron by neuron: block_size_ x rows, column-major.
  struct Workspace {
    std::vector<Matrix> activations;  // per weight layer: outputs of that layer
    std::vector<Matrix> deltas;       // per weight layer: d cost / d (pre-activation), unscaled
    Matrix error;                     // block_size_ x outputs
    Vector gradient;                  // P, unscaled accumulator
    Matrix jacobian;                  // (outputs * jacobian_block_size_) x P slice of J
    Vector flat_error;                // outputs * jacobian_block_size_
    Matrix jt_j;                      // chunks > 0: this chunk's J^T J (lower triangle)
    Vector jt_r;                      // chunks > 0: this chunk's J^T e
    Matrix delta_pairs;               // jacobian_block_size_ x H(H+1)/2: sum_k delta_a delta_b
    Matrix input_pairs;               // jacobian_block_size_ x (n_in+1)(n_in+2)/2: x_a x_b
    Matrix pair_gram;                 // delta_pairs^T input_pairs, summed over the chunk
    double sse = 0.0;
    double cpu_seconds = 0.0;  // thread CPU time of this chunk in the last evaluation
  };

  void Initialize();
  void AllocateWorkspace(Eigen::Index block_size, Eigen::Index jacobian_block_size);
  // Number of chunks for an evaluation of `work_per_sample` units per sample.
  int Chunks(double work_per_sample) const;
  // Runs chunk(c, begin, end) for c < chunks over [begin, end) sample ranges, on threads.
  template <typename Body>
  void RunChunks(int chunks, const Body& body);
  // Forward pass of samples [begin, begin + count) into w.activations.
  void Forward(Workspace& w, const double* x, Eigen::Index begin, Eigen::Index count) const;
  // Output error of the current block into w.error; returns the block's sum of squared errors.
  double BlockError(Workspace& w, Eigen::Index begin, Eigen::Index count) const;
  // w.deltas.back() = w.error .* f'(outputs).
  void OutputDeltas(Workspace& w, Eigen::Index count) const;
  // w.deltas[l - 1] = (W_l^T w.deltas[l]) .* f'(w.activations[l - 1]).
  void PropagateDelta(Workspace& w, const double* x, std::size_t layer, Eigen::Index count) const;
  // Back-propagates w.deltas.back() and accumulates the unscaled gradient into `gradient`.
  void Backward(Workspace& w, const double* x, Eigen::Index begin, Eigen::Index count,
                double* gradient) const;
  // Cost (and gradient) sums of samples [begin, end) into w.sse and w.gradient.
  void GradientChunk(Workspace& w, const double* x, Eigen::Index begin, Eigen::Index end,
                     bool with_gradient) const;
  // J^T J (lower triangle) and J^T e of samples [begin, end) accumulated into jt_j / jt_r.
  void NormalEquationsChunk(Workspace& w, const double* x, Eigen::Index begin, Eigen::Index end,
                            double* jt_j, double* jt_r) const;

  NetworkSpec spec_;
  std::vector<LayerLayout> layout_;
  Matrix inputs_;
  Matrix targets_;
  Matrix inputs_t_;   // samples x inputs (transposed copy for the SIMD kernels)
  Matrix targets_t_;  // samples x outputs
  double regularization_ = 0.0;
  int threads_ = 1;
  bool use_blas_ = false;
  double min_work_per_chunk_ = kMinWorkPerChunk;
  NetworkObjectiveOptions::FirstLayerPairs first_layer_pairs_mode_ =
      NetworkObjectiveOptions::FirstLayerPairs::kAuto;
  bool first_layer_pairs_ = false;  // the pair products are used (BLAS path, enough saving)
  Eigen::Index first_layer_columns_ = 0;  // H (n_in + 1): the first layer's [W | b]
  ThreadStarter start_thread_;
  Eigen::Index num_parameters_ = 0;
  Eigen::Index block_size_ = 0;
  Eigen::Index jacobian_block_size_ = 0;
  double last_mse_ = 0.0;
  int last_chunks_ = 1;
  bool last_thread_start_failed_ = false;
  double last_critical_path_cpu_seconds_ = 0.0;
  std::vector<Workspace> workspaces_;  // one per chunk (threads_ of them at most)
};

// The SIMD kernel set the objective uses on this CPU ("sse2", "avx2+fma" or "avx512f"; chosen at
// start-up, the library itself being built for the baseline instruction set).
std::string_view NetworkKernelName();
// For tests: force kernel set 0 = sse2, 1 = avx2+fma, 2 = avx512f, or -1 = the automatic choice.
// Returns false (and changes nothing) when this CPU lacks it. Not thread-safe.
bool SetNetworkKernelForTesting(int kernel);

// Whether this build links a BLAS for the normal equations (CMake option PROPSENSE_BLAS), and its
// name and CPU kernel ("OpenBLAS 0.3.21 Haswell"; "none").
bool NetworkObjectiveHasBlas();
std::string NetworkObjectiveBlasName();

}  // namespace propsense::train
