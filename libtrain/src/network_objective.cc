#include "propsense/train/network_objective.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "internal/network_kernels.h"
#include "propsense/train/error.h"

namespace propsense::train {
namespace internal {
namespace {

#define PROPSENSE_KERNEL_SUFFIX Sse2
#define PROPSENSE_KERNEL_TARGET "sse2"
#define PROPSENSE_KERNEL_WIDTH 2
#include "internal/dense_kernel.inc"
#undef PROPSENSE_KERNEL_SUFFIX
#undef PROPSENSE_KERNEL_TARGET
#undef PROPSENSE_KERNEL_WIDTH

#define PROPSENSE_KERNEL_SUFFIX Avx2
#define PROPSENSE_KERNEL_TARGET "avx2,fma"
#define PROPSENSE_KERNEL_WIDTH 4
#include "internal/dense_kernel.inc"
#undef PROPSENSE_KERNEL_SUFFIX
#undef PROPSENSE_KERNEL_TARGET
#undef PROPSENSE_KERNEL_WIDTH

#define PROPSENSE_KERNEL_SUFFIX Avx512
#define PROPSENSE_KERNEL_TARGET "avx512f"
#define PROPSENSE_KERNEL_WIDTH 8
#include "internal/dense_kernel.inc"
#undef PROPSENSE_KERNEL_SUFFIX
#undef PROPSENSE_KERNEL_TARGET
#undef PROPSENSE_KERNEL_WIDTH

DenseKernels Select() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return {DenseAvx512, OuterAvx512, "avx512f"};
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    return {DenseAvx2, OuterAvx2, "avx2+fma"};
  }
  return {DenseSse2, OuterSse2, "sse2"};
}

}  // namespace

DenseKernels& MutableKernels() {
  static DenseKernels kernels = Select();
  return kernels;
}

const DenseKernels& SelectedDenseKernels() { return MutableKernels(); }

}  // namespace internal

std::string_view NetworkKernelName() { return internal::SelectedDenseKernels().name; }

bool SetNetworkKernelForTesting(int kernel) {
  __builtin_cpu_init();
  internal::DenseKernels& k = internal::MutableKernels();
  if (kernel == 0) {
    k = {internal::DenseSse2, internal::OuterSse2, "sse2"};
  } else if (kernel == 1 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    k = {internal::DenseAvx2, internal::OuterAvx2, "avx2+fma"};
  } else if (kernel == 2 && __builtin_cpu_supports("avx512f")) {
    k = {internal::DenseAvx512, internal::OuterAvx512, "avx512f"};
  } else if (kernel < 0) {
    k = internal::Select();
  } else {
    return false;
  }
  return true;
}

namespace {

using ConstMap = Eigen::Map<const Matrix>;
using MutableMap = Eigen::Map<Matrix>;

// Eigen keeps GEMM packing buffers on the stack up to EIGEN_STACK_ALLOCATION_LIMIT (128 KiB);
// blocks of samples are sized so that (widest layer) x (block) doubles stay well below it, which
// also keeps a block's activations in L2 cache.
constexpr Eigen::Index kBlockDoubles = 8192;  // 64 KiB

}  // namespace

NetworkObjective::NetworkObjective(const NetworkSpec& spec, Matrix inputs, Matrix targets,
                                   double regularization)
    : spec_(spec),
      inputs_(std::move(inputs)),
      targets_(std::move(targets)),
      regularization_(regularization) {
  std::string error;
  if (!spec_.IsValid(&error)) throw InputError("network spec: " + error);
  if (inputs_.rows() != spec_.num_inputs) {
    throw InputError("network objective: inputs have " + std::to_string(inputs_.rows()) +
                     " rows, the network expects num_inputs = " +
                     std::to_string(spec_.num_inputs));
  }
  if (targets_.rows() != spec_.num_outputs) {
    throw InputError("network objective: targets have " + std::to_string(targets_.rows()) +
                     " rows, the network expects num_outputs = " +
                     std::to_string(spec_.num_outputs));
  }
  if (inputs_.cols() != targets_.cols()) {
    throw InputError("network objective: inputs have " + std::to_string(inputs_.cols()) +
                     " samples (columns) but targets have " + std::to_string(targets_.cols()));
  }
  if (inputs_.cols() == 0) throw InputError("network objective: the data set has no samples");
  if (!(regularization_ >= 0.0 && regularization_ <= 1.0)) {
    throw InputError("network objective: regularization must be in [0, 1], got " +
                     std::to_string(regularization_));
  }
  layout_ = ComputeLayout(spec_);
  num_parameters_ = spec_.num_parameters();
  inputs_t_ = inputs_.transpose();
  targets_t_ = targets_.transpose();

  Eigen::Index widest = spec_.num_inputs;
  for (const LayerLayout& layer : layout_) widest = std::max<Eigen::Index>(widest, layer.rows);
  // A multiple of 8 samples, so only the last block has a scalar tail for any vector width.
  AllocateWorkspace(std::clamp<Eigen::Index>(kBlockDoubles / widest / 8 * 8, 8, 1024));
}

void NetworkObjective::set_block_size(Eigen::Index samples) {
  if (samples < 1) {
    throw InputError("network objective: block size must be >= 1, got " + std::to_string(samples));
  }
  AllocateWorkspace(samples);
}

void NetworkObjective::AllocateWorkspace(Eigen::Index block_size) {
  block_size_ = std::min(block_size, inputs_.cols());
  const Eigen::Index jacobian_columns =
      std::max<Eigen::Index>(1, kBlockDoubles / (num_parameters_ * spec_.num_outputs));
  jacobian_block_size_ = std::min(jacobian_columns, block_size_);
  activations_.clear();
  deltas_.clear();
  for (const LayerLayout& layer : layout_) {
    activations_.emplace_back(block_size_, layer.rows);
    deltas_.emplace_back(block_size_, layer.rows);
  }
  error_.resize(block_size_, spec_.num_outputs);
  gradient_.resize(num_parameters_);
  jacobian_.resize(spec_.num_outputs * jacobian_block_size_, num_parameters_);
  flat_error_.resize(spec_.num_outputs * jacobian_block_size_);
}

Eigen::Index NetworkObjective::num_parameters() const { return num_parameters_; }
Eigen::Index NetworkObjective::num_residuals() const {
  return targets_.rows() * targets_.cols();
}
Eigen::Index NetworkObjective::num_samples() const { return inputs_.cols(); }
const Matrix& NetworkObjective::inputs() const { return inputs_; }
const Matrix& NetworkObjective::targets() const { return targets_; }

// Internally a block's values are stored neuron by neuron (block_size_ x rows, column-major), so
// the SIMD kernels run across samples; the transposed copies inputs_t_ / targets_t_ (samples x
// features) give the same layout for the data. Element-wise steps run column by column.
void NetworkObjective::Forward(const double* x, Eigen::Index begin, Eigen::Index count) {
  const internal::DenseKernels& k = internal::SelectedDenseKernels();
  const Eigen::Index n = inputs_t_.rows();
  const double* input = inputs_t_.data() + begin;
  for (std::size_t l = 0; l < layout_.size(); ++l) {
    const LayerLayout& layer = layout_[l];
    double* out = activations_[l].data();
    const double* in = l == 0 ? input : activations_[l - 1].data();
    const Eigen::Index in_stride = l == 0 ? n : block_size_;
    k.dense(x + layer.offset, 1, layer.rows, x + layer.bias_offset(), layer.rows, layer.fan_in,
            in, in_stride, out, block_size_, count, false);
    if (layer.shortcut_columns > 0) {
      k.dense(x + layer.shortcut_offset(), 1, layer.rows, nullptr, layer.rows,
              layer.shortcut_columns, input, n, out, block_size_, count, true);
    }
    if (count == block_size_) {
      ApplyActivation(layer.activation, out, count * layer.rows);
    } else {
      for (int j = 0; j < layer.rows; ++j) {
        ApplyActivation(layer.activation, out + j * block_size_, count);
      }
    }
  }
}

double NetworkObjective::BlockError(Eigen::Index begin, Eigen::Index count) {
  double sse = 0.0;
  for (Eigen::Index k = 0; k < spec_.num_outputs; ++k) {
    Eigen::Map<Vector> e(error_.col(k).data(), count);
    e = activations_.back().col(k).head(count) - targets_t_.col(k).segment(begin, count);
    sse += e.squaredNorm();
  }
  return sse;
}

void NetworkObjective::OutputDeltas(Eigen::Index count) {
  const Activation activation = layout_.back().activation;
  for (Eigen::Index k = 0; k < spec_.num_outputs; ++k) {
    deltas_.back().col(k).head(count) = error_.col(k).head(count);
    MultiplyByDerivative(activation, activations_.back().col(k).data(),
                         deltas_.back().col(k).data(), count);
  }
}

void NetworkObjective::PropagateDelta(const double* x, std::size_t layer_index,
                                      Eigen::Index count) {
  const internal::DenseKernels& k = internal::SelectedDenseKernels();
  const LayerLayout& layer = layout_[layer_index];
  const LayerLayout& below = layout_[layer_index - 1];
  double* delta_below = deltas_[layer_index - 1].data();
  // delta_below_i = sum_j W(j, i) delta_j, i.e. W^T with steps (rows, 1).
  k.dense(x + layer.offset, layer.rows, 1, nullptr, below.rows, layer.rows,
          deltas_[layer_index].data(), block_size_, delta_below, block_size_, count, false);
  for (int i = 0; i < below.rows; ++i) {
    MultiplyByDerivative(below.activation, activations_[layer_index - 1].data() + i * block_size_,
                         delta_below + i * block_size_, count);
  }
}

void NetworkObjective::Backward(const double* x, Eigen::Index begin, Eigen::Index count,
                                double* gradient) {
  const internal::DenseKernels& k = internal::SelectedDenseKernels();
  const Eigen::Index n = inputs_t_.rows();
  const double* input = inputs_t_.data() + begin;
  for (std::size_t l = layout_.size(); l-- > 0;) {
    const LayerLayout& layer = layout_[l];
    const double* delta = deltas_[l].data();
    const double* previous = l == 0 ? input : activations_[l - 1].data();
    const Eigen::Index previous_stride = l == 0 ? n : block_size_;
    k.outer(delta, block_size_, layer.rows, previous, previous_stride, layer.fan_in, count,
            gradient + layer.offset, gradient + layer.bias_offset());
    if (layer.shortcut_columns > 0) {
      k.outer(delta, block_size_, layer.rows, input, n, layer.shortcut_columns, count,
              gradient + layer.shortcut_offset(), nullptr);
    }
    if (l > 0) PropagateDelta(x, l, count);
  }
}

bool NetworkObjective::Evaluate(const Eigen::Ref<const Vector>& x, double* cost,
                                Vector* gradient) {
  const double* w = x.data();
  const Eigen::Index n = inputs_.cols();
  if (gradient != nullptr) gradient_.setZero();
  double sse = 0.0;
  for (Eigen::Index begin = 0; begin < n; begin += block_size_) {
    const Eigen::Index count = std::min(block_size_, n - begin);
    Forward(w, begin, count);
    sse += BlockError(begin, count);
    if (gradient != nullptr) {
      OutputDeltas(count);
      Backward(w, begin, count, gradient_.data());
    }
  }
  const double m = static_cast<double>(num_residuals());
  const double p = static_cast<double>(num_parameters_);
  const double r = regularization_;
  last_mse_ = sse / m;
  const double msw = r > 0.0 ? x.squaredNorm() / p : 0.0;
  // MATLAB performParam.regularization: perf = (1 - r) mse + r msw.
  *cost = (1.0 - r) * last_mse_ + r * msw;
  if (gradient != nullptr) {
    if (gradient->size() != num_parameters_) gradient->resize(num_parameters_);
    if (r > 0.0) {
      gradient->noalias() = (2.0 * (1.0 - r) / m) * gradient_ + (2.0 * r / p) * x;
    } else {
      gradient->noalias() = (2.0 / m) * gradient_;
    }
    if (!gradient->allFinite()) return false;
  }
  return std::isfinite(*cost);
}

bool NetworkObjective::EvaluateSample(const Eigen::Ref<const Vector>& x, Eigen::Index sample,
                                      double* cost, Vector* gradient) {
  if (sample < 0 || sample >= inputs_.cols()) {
    throw InputError("network objective: sample " + std::to_string(sample) +
                     " is outside [0, " + std::to_string(inputs_.cols()) + ")");
  }
  const double* w = x.data();
  Forward(w, sample, 1);
  const double se = BlockError(sample, 1);
  const double m = static_cast<double>(spec_.num_outputs);
  const double p = static_cast<double>(num_parameters_);
  const double r = regularization_;
  const double msw = r > 0.0 ? x.squaredNorm() / p : 0.0;
  *cost = (1.0 - r) * se / m + r * msw;
  if (gradient != nullptr) {
    gradient_.setZero();
    OutputDeltas(1);
    Backward(w, sample, 1, gradient_.data());
    if (gradient->size() != num_parameters_) gradient->resize(num_parameters_);
    if (r > 0.0) {
      gradient->noalias() = (2.0 * (1.0 - r) / m) * gradient_ + (2.0 * r / p) * x;
    } else {
      gradient->noalias() = (2.0 / m) * gradient_;
    }
    if (!gradient->allFinite()) return false;
  }
  return std::isfinite(*cost);
}

bool NetworkObjective::EvaluateNormalEquations(const Eigen::Ref<const Vector>& x,
                                               double* sum_squared_residuals, Vector* jt_r,
                                               Matrix* jt_j) {
  const double* w = x.data();
  const Eigen::Index n = inputs_.cols();
  const Eigen::Index outputs = spec_.num_outputs;
  const Eigen::Index np = num_parameters_;
  const Eigen::Index nt = inputs_t_.rows();
  if (jt_r->size() != np) jt_r->resize(np);
  if (jt_j->rows() != np || jt_j->cols() != np) jt_j->resize(np, np);
  jt_r->setZero();
  jt_j->setZero();
  double sse = 0.0;
  using Column = Eigen::Map<const Eigen::ArrayXd>;
  for (Eigen::Index begin = 0; begin < n; begin += jacobian_block_size_) {
    const Eigen::Index count = std::min(jacobian_block_size_, n - begin);
    const Eigen::Index rows = outputs * count;
    Forward(w, begin, count);
    sse += BlockError(begin, count);
    const double* input = inputs_t_.data() + begin;
    // One back-propagation per output k gives the Jacobian rows d y_k(s) / d w for all samples s
    // of the block, stored as rows k * count + s of jacobian_.
    for (Eigen::Index k = 0; k < outputs; ++k) {
      for (Eigen::Index o = 0; o < outputs; ++o) {
        if (o == k) {
          deltas_.back().col(o).head(count).setOnes();
          MultiplyByDerivative(layout_.back().activation, activations_.back().col(o).data(),
                               deltas_.back().col(o).data(), count);
        } else {
          deltas_.back().col(o).head(count).setZero();
        }
      }
      for (std::size_t l = layout_.size(); l-- > 0;) {
        const LayerLayout& layer = layout_[l];
        const double* previous = l == 0 ? input : activations_[l - 1].data();
        const Eigen::Index previous_stride = l == 0 ? nt : block_size_;
        for (int j = 0; j < layer.rows; ++j) {
          const Column delta(deltas_[l].data() + j * block_size_, count);
          for (int i = 0; i < layer.fan_in; ++i) {
            jacobian_.col(layer.offset + j + Eigen::Index{i} * layer.rows)
                .segment(k * count, count)
                .array() = delta * Column(previous + i * previous_stride, count);
          }
          jacobian_.col(layer.bias_offset() + j).segment(k * count, count).array() = delta;
          for (int i = 0; i < layer.shortcut_columns; ++i) {
            jacobian_.col(layer.shortcut_offset() + j + Eigen::Index{i} * layer.rows)
                .segment(k * count, count)
                .array() = delta * Column(input + i * nt, count);
          }
        }
        if (l > 0) PropagateDelta(w, l, count);
      }
      flat_error_.segment(k * count, count) = error_.col(k).head(count);
    }
    const Eigen::Map<const Matrix, 0, Eigen::OuterStride<>> jacobian(
        jacobian_.data(), rows, np, Eigen::OuterStride<>(jacobian_.rows()));
    jt_r->noalias() += jacobian.transpose() * flat_error_.head(rows);
    jt_j->selfadjointView<Eigen::Lower>().rankUpdate(jacobian.transpose());
  }
  // Mirror the lower triangle into the upper one.
  for (Eigen::Index j = 1; j < np; ++j) {
    jt_j->row(j - 1).tail(np - j) = jt_j->col(j - 1).tail(np - j).transpose();
  }
  const double m = static_cast<double>(num_residuals());
  const double p = static_cast<double>(np);
  const double r = regularization_;
  last_mse_ = sse / m;
  *sum_squared_residuals = sse;
  if (r > 0.0) {
    // Pseudo-residuals sqrt(r m / P) w fold the weight penalty into the least-squares form.
    const double weight_scale = r * m / p;
    *jt_j *= (1.0 - r);
    jt_j->diagonal().array() += weight_scale;
    *jt_r = (1.0 - r) * *jt_r + weight_scale * x;
    *sum_squared_residuals = (1.0 - r) * sse + weight_scale * x.squaredNorm();
  }
  return std::isfinite(*sum_squared_residuals) && jt_r->allFinite() && jt_j->allFinite();
}

void NetworkObjective::Residuals(const Eigen::Ref<const Vector>& x, Vector* residuals) const {
  Network network(spec_);
  network.set_parameters(x);
  Matrix outputs;
  network.Predict(inputs_, &outputs);
  const double r = regularization_;
  const Eigen::Index m = num_residuals();
  residuals->resize(m + (r > 0.0 ? num_parameters_ : 0));
  Eigen::Map<Matrix>(residuals->data(), outputs.rows(), outputs.cols()) =
      std::sqrt(1.0 - r) * (outputs - targets_);
  if (r > 0.0) {
    residuals->tail(num_parameters_) =
        std::sqrt(r * static_cast<double>(m) / static_cast<double>(num_parameters_)) * x;
  }
}

}  // namespace propsense::train
