#pragma once
// The mean-squared-error objective of a feed-forward network on a fixed data set.
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "propsense/train/network.h"
#include "propsense/train/objective.h"

namespace propsense::train {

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
// NetworkKernelName) run across samples. bench/bench_gradient measures it. Not thread-safe: one
// objective per thread (the workspace is per object).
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
  // The residual vector whose Jacobian the normal equations describe: (1 - r)^(1/2) (y - t) in
  // sample-major order (outputs of sample 0, then sample 1, ...), followed, when r > 0, by the
  // P pseudo-residuals (r m / P)^(1/2) w. For checks and tests; allocates.
  void Residuals(const Eigen::Ref<const Vector>& x, Vector* residuals) const;

 private:
  void AllocateWorkspace(Eigen::Index block_size);
  // Forward pass of samples [begin, begin + count) into activations_.
  void Forward(const double* x, Eigen::Index begin, Eigen::Index count);
  // Output error of the current block into error_; returns the block's sum of squared errors.
  double BlockError(Eigen::Index begin, Eigen::Index count);
  // deltas_.back() = error_ .* f'(outputs).
  void OutputDeltas(Eigen::Index count);
  // deltas_[l - 1] = (W_l^T deltas_[l]) .* f'(activations_[l - 1]).
  void PropagateDelta(const double* x, std::size_t layer, Eigen::Index count);
  // Back-propagates deltas_.back() and accumulates the unscaled gradient into `gradient`.
  void Backward(const double* x, Eigen::Index begin, Eigen::Index count, double* gradient);

  NetworkSpec spec_;
  std::vector<LayerLayout> layout_;
  Matrix inputs_;
  Matrix targets_;
  Matrix inputs_t_;   // samples x inputs (transposed copy for the SIMD kernels)
  Matrix targets_t_;  // samples x outputs
  double regularization_ = 0.0;
  Eigen::Index num_parameters_ = 0;
  Eigen::Index block_size_ = 0;
  Eigen::Index jacobian_block_size_ = 0;
  double last_mse_ = 0.0;
  // Workspace (sized once).
  // Block values are stored neuron by neuron: block_size_ x rows, column-major.
  std::vector<Matrix> activations_;  // per weight layer: outputs of that layer
  std::vector<Matrix> deltas_;       // per weight layer: d cost / d (pre-activation), unscaled
  Matrix error_;                     // block_size_ x outputs
  Vector gradient_;                  // P, unscaled accumulator
  Matrix jacobian_;                  // (outputs * jacobian_block_size_) x P slice of J
  Vector flat_error_;                // outputs * jacobian_block_size_
};

// The SIMD kernel set the objective uses on this CPU ("sse2", "avx2+fma" or "avx512f"; chosen at
// start-up, the library itself being built for the baseline instruction set).
std::string_view NetworkKernelName();
// For tests: force kernel set 0 = sse2, 1 = avx2+fma, 2 = avx512f, or -1 = the automatic choice.
// Returns false (and changes nothing) when this CPU lacks it. Not thread-safe.
bool SetNetworkKernelForTesting(int kernel);

}  // namespace propsense::train
