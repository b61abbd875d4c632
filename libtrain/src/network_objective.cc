#include "propsense/train/network_objective.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <string>
#include <thread>
#include <utility>

#include "internal/blas.h"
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

bool NetworkObjectiveHasBlas() { return internal::kHaveBlas; }
std::string NetworkObjectiveBlasName() { return internal::BlasName(); }

namespace {

// Eigen keeps GEMM packing buffers on the stack up to EIGEN_STACK_ALLOCATION_LIMIT (128 KiB);
// blocks of samples are sized so that (widest layer) x (block) doubles stay well below it, which
// also keeps a block's activations in L2 cache. The Eigen normal-equation path keeps its Jacobian
// slices this small for the same reason (no heap allocation inside rankUpdate).
constexpr Eigen::Index kBlockDoubles = 8192;  // 64 KiB
// The BLAS path's Jacobian slices: dsyrk reaches its peak for inner dimensions of a few hundred
// (its own packing makes the slice's size in cache secondary); 2 MiB per chunk.
constexpr Eigen::Index kBlasJacobianDoubles = 262144;

// CPU time of the calling thread (for the critical-path figure of benchmarks).
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

int HardwareThreads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

}  // namespace

NetworkObjective::NetworkObjective(const NetworkSpec& spec, Matrix inputs, Matrix targets,
                                   double regularization)
    : NetworkObjective(spec, std::move(inputs), std::move(targets),
                       NetworkObjectiveOptions{regularization, 1, true,
                                               NetworkObjectiveOptions::FirstLayerPairs::kAuto,
                                               kMinWorkPerChunk, StartStdThread}) {}

NetworkObjective::NetworkObjective(const NetworkSpec& spec, Matrix inputs, Matrix targets,
                                   const NetworkObjectiveOptions& options)
    : spec_(spec),
      inputs_(std::move(inputs)),
      targets_(std::move(targets)),
      regularization_(options.regularization),
      use_blas_(options.use_blas && internal::kHaveBlas),
      min_work_per_chunk_(options.min_work_per_chunk),
      first_layer_pairs_mode_(options.first_layer_pairs),
      start_thread_(options.start_thread ? options.start_thread : StartStdThread) {
  if (options.threads < 0) {
    throw InputError("network objective: threads must be >= 0 (0 = every hardware thread), got " +
                     std::to_string(options.threads));
  }
  if (!(options.min_work_per_chunk >= 0.0)) {
    throw InputError("network objective: min_work_per_chunk must be >= 0, got " +
                     std::to_string(options.min_work_per_chunk));
  }
  threads_ = options.threads == 0 ? HardwareThreads() : options.threads;
  Initialize();
}

void NetworkObjective::Initialize() {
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
  if (use_blas_) internal::UseOneBlasThread();
  layout_ = ComputeLayout(spec_);
  num_parameters_ = spec_.num_parameters();
  inputs_t_ = inputs_.transpose();
  targets_t_ = targets_.transpose();

  // Per sample, dsyrk's lower triangle of the first block costs outputs (H (n_in+1))^2 flops,
  // the pair GEMM 2 H(H+1)/2 (n_in+1)(n_in+2)/2, and forming the delta pairs about 64 flops'
  // worth of memory traffic per pair and output (bench_lm).
  {
    using Mode = NetworkObjectiveOptions::FirstLayerPairs;
    const LayerLayout& first = layout_.front();
    const double h = first.rows;
    const double c = first.fan_in + 1.0;
    const double outputs = spec_.num_outputs;
    const double plain = outputs * (h * c) * (h * c);
    const double pairs = 2.0 * (h * (h + 1.0) / 2.0) * (c * (c + 1.0) / 2.0);
    const double forming = 64.0 * outputs * h * (h + 1.0) / 2.0;
    const bool possible =
        use_blas_ && first.offset == 0 && first.shortcut_columns == 0 && layout_.size() > 1;
    first_layer_pairs_ = possible && (first_layer_pairs_mode_ == Mode::kAlways ||
                                      (first_layer_pairs_mode_ == Mode::kAuto &&
                                       plain - pairs >= forming));
    first_layer_columns_ = first_layer_pairs_ ? first.rows * (first.fan_in + 1) : 0;
  }
  Eigen::Index widest = spec_.num_inputs;
  for (const LayerLayout& layer : layout_) widest = std::max<Eigen::Index>(widest, layer.rows);
  // A multiple of 8 samples, so only the last block has a scalar tail for any vector width.
  const Eigen::Index block = std::clamp<Eigen::Index>(kBlockDoubles / widest / 8 * 8, 8, 1024);
  const Eigen::Index per_sample = num_parameters_ * spec_.num_outputs;
  Eigen::Index jacobian_block = std::max<Eigen::Index>(1, kBlockDoubles / per_sample);
  if (use_blas_) {
    // A multiple of the forward block, so that every slice but the last is made of full blocks.
    jacobian_block = std::max<Eigen::Index>(1, kBlasJacobianDoubles / per_sample);
    if (jacobian_block > block) jacobian_block = jacobian_block / block * block;
  }
  AllocateWorkspace(block, jacobian_block);
}

void NetworkObjective::set_block_size(Eigen::Index samples) {
  if (samples < 1) {
    throw InputError("network objective: block size must be >= 1, got " + std::to_string(samples));
  }
  AllocateWorkspace(samples, jacobian_block_size_);
}

void NetworkObjective::set_jacobian_block_size(Eigen::Index samples) {
  if (samples < 1) {
    throw InputError("network objective: Jacobian block size must be >= 1, got " +
                     std::to_string(samples));
  }
  AllocateWorkspace(block_size_, samples);
}

void NetworkObjective::set_threads(int threads) {
  if (threads < 0) {
    throw InputError("network objective: threads must be >= 0 (0 = every hardware thread), got " +
                     std::to_string(threads));
  }
  threads_ = threads == 0 ? HardwareThreads() : threads;
  AllocateWorkspace(block_size_, jacobian_block_size_);
}

void NetworkObjective::AllocateWorkspace(Eigen::Index block_size, Eigen::Index jacobian_block_size) {
  const Eigen::Index n = inputs_.cols();
  block_size_ = std::min(block_size, n);
  jacobian_block_size_ = std::min(jacobian_block_size, n);
  // No more workspaces than chunks can ever be used (each chunk has at least one sample).
  const std::size_t count = static_cast<std::size_t>(std::min<Eigen::Index>(threads_, n));
  workspaces_.clear();
  workspaces_.resize(count);
  for (Workspace& w : workspaces_) {
    for (const LayerLayout& layer : layout_) {
      w.activations.emplace_back(block_size_, layer.rows);
      w.deltas.emplace_back(block_size_, layer.rows);
    }
    w.error.resize(block_size_, spec_.num_outputs);
    w.gradient.resize(num_parameters_);
    w.jacobian.resize(spec_.num_outputs * jacobian_block_size_, num_parameters_);
    w.flat_error.resize(spec_.num_outputs * jacobian_block_size_);
    if (first_layer_pairs_) {
      const Eigen::Index h = layout_.front().rows;
      const Eigen::Index c = layout_.front().fan_in + 1;
      w.delta_pairs.resize(jacobian_block_size_, h * (h + 1) / 2);
      w.input_pairs.resize(jacobian_block_size_, c * (c + 1) / 2);
      w.pair_gram.resize(h * (h + 1) / 2, c * (c + 1) / 2);
    }
  }
}

Eigen::Index NetworkObjective::num_parameters() const { return num_parameters_; }
Eigen::Index NetworkObjective::num_residuals() const {
  return targets_.rows() * targets_.cols();
}
Eigen::Index NetworkObjective::num_samples() const { return inputs_.cols(); }
const Matrix& NetworkObjective::inputs() const { return inputs_; }
const Matrix& NetworkObjective::targets() const { return targets_; }

int NetworkObjective::Chunks(double work_per_sample) const {
  const double n = static_cast<double>(inputs_.cols());
  const double worth = min_work_per_chunk_ > 0.0
                           ? std::floor(n * work_per_sample / min_work_per_chunk_)
                           : static_cast<double>(threads_);
  const int by_work = worth >= static_cast<double>(threads_) ? threads_
                                                             : std::max(1, static_cast<int>(worth));
  return std::min<int>(by_work, static_cast<int>(workspaces_.size()));
}

// Chunk c covers samples [c n / chunks, (c + 1) n / chunks): fixed by the chunk count alone, so
// which thread ran it (or whether its thread started at all) cannot change the result.
template <typename Body>
void NetworkObjective::RunChunks(int chunks, const Body& body) {
  const Eigen::Index n = inputs_.cols();
  auto range = [n, chunks](int c, Eigen::Index* begin, Eigen::Index* end) {
    *begin = n * c / chunks;
    *end = n * (c + 1) / chunks;
  };
  last_chunks_ = chunks;
  last_thread_start_failed_ = false;
  auto timed = [&](int c, Eigen::Index begin, Eigen::Index end) {
    const double start = ThreadCpuSeconds();
    body(c, begin, end);
    workspaces_[static_cast<std::size_t>(c)].cpu_seconds = ThreadCpuSeconds() - start;
  };
  if (chunks == 1) {
    timed(0, Eigen::Index{0}, n);
  } else {
    const ParallelForReport report = ParallelFor(
        chunks, chunks,
        [&](int c) {
          Eigen::Index begin = 0;
          Eigen::Index end = 0;
          range(c, &begin, &end);
          timed(c, begin, end);
        },
        start_thread_);
    last_thread_start_failed_ = report.start_failed;
  }
  last_critical_path_cpu_seconds_ = 0.0;
  for (int c = 0; c < chunks; ++c) {
    last_critical_path_cpu_seconds_ = std::max(
        last_critical_path_cpu_seconds_, workspaces_[static_cast<std::size_t>(c)].cpu_seconds);
  }
}

// Internally a block's values are stored neuron by neuron (block_size_ x rows, column-major), so
// the SIMD kernels run across samples; the transposed copies inputs_t_ / targets_t_ (samples x
// features) give the same layout for the data. Element-wise steps run column by column.
void NetworkObjective::Forward(Workspace& w, const double* x, Eigen::Index begin,
                               Eigen::Index count) const {
  const internal::DenseKernels& k = internal::SelectedDenseKernels();
  const Eigen::Index n = inputs_t_.rows();
  const double* input = inputs_t_.data() + begin;
  for (std::size_t l = 0; l < layout_.size(); ++l) {
    const LayerLayout& layer = layout_[l];
    double* out = w.activations[l].data();
    const double* in = l == 0 ? input : w.activations[l - 1].data();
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

double NetworkObjective::BlockError(Workspace& w, Eigen::Index begin, Eigen::Index count) const {
  double sse = 0.0;
  for (Eigen::Index k = 0; k < spec_.num_outputs; ++k) {
    Eigen::Map<Vector> e(w.error.col(k).data(), count);
    e = w.activations.back().col(k).head(count) - targets_t_.col(k).segment(begin, count);
    sse += e.squaredNorm();
  }
  return sse;
}

void NetworkObjective::OutputDeltas(Workspace& w, Eigen::Index count) const {
  const Activation activation = layout_.back().activation;
  for (Eigen::Index k = 0; k < spec_.num_outputs; ++k) {
    w.deltas.back().col(k).head(count) = w.error.col(k).head(count);
    MultiplyByDerivative(activation, w.activations.back().col(k).data(),
                         w.deltas.back().col(k).data(), count);
  }
}

void NetworkObjective::PropagateDelta(Workspace& w, const double* x, std::size_t layer_index,
                                      Eigen::Index count) const {
  const internal::DenseKernels& k = internal::SelectedDenseKernels();
  const LayerLayout& layer = layout_[layer_index];
  const LayerLayout& below = layout_[layer_index - 1];
  double* delta_below = w.deltas[layer_index - 1].data();
  // delta_below_i = sum_j W(j, i) delta_j, i.e. W^T with steps (rows, 1).
  k.dense(x + layer.offset, layer.rows, 1, nullptr, below.rows, layer.rows,
          w.deltas[layer_index].data(), block_size_, delta_below, block_size_, count, false);
  for (int i = 0; i < below.rows; ++i) {
    MultiplyByDerivative(below.activation,
                         w.activations[layer_index - 1].data() + i * block_size_,
                         delta_below + i * block_size_, count);
  }
}

void NetworkObjective::Backward(Workspace& w, const double* x, Eigen::Index begin,
                                Eigen::Index count, double* gradient) const {
  const internal::DenseKernels& k = internal::SelectedDenseKernels();
  const Eigen::Index n = inputs_t_.rows();
  const double* input = inputs_t_.data() + begin;
  for (std::size_t l = layout_.size(); l-- > 0;) {
    const LayerLayout& layer = layout_[l];
    const double* delta = w.deltas[l].data();
    const double* previous = l == 0 ? input : w.activations[l - 1].data();
    const Eigen::Index previous_stride = l == 0 ? n : block_size_;
    k.outer(delta, block_size_, layer.rows, previous, previous_stride, layer.fan_in, count,
            gradient + layer.offset, gradient + layer.bias_offset());
    if (layer.shortcut_columns > 0) {
      k.outer(delta, block_size_, layer.rows, input, n, layer.shortcut_columns, count,
              gradient + layer.shortcut_offset(), nullptr);
    }
    if (l > 0) PropagateDelta(w, x, l, count);
  }
}

void NetworkObjective::GradientChunk(Workspace& w, const double* x, Eigen::Index begin,
                                     Eigen::Index end, bool with_gradient) const {
  if (with_gradient) w.gradient.setZero();
  w.sse = 0.0;
  for (Eigen::Index b = begin; b < end; b += block_size_) {
    const Eigen::Index count = std::min(block_size_, end - b);
    Forward(w, x, b, count);
    w.sse += BlockError(w, b, count);
    if (with_gradient) {
      OutputDeltas(w, count);
      Backward(w, x, b, count, w.gradient.data());
    }
  }
}

bool NetworkObjective::Evaluate(const Eigen::Ref<const Vector>& x, double* cost,
                                Vector* gradient) {
  const double* w = x.data();
  const bool with_gradient = gradient != nullptr;
  const int chunks = Chunks(static_cast<double>(num_parameters_));
  RunChunks(chunks, [&](int c, Eigen::Index begin, Eigen::Index end) {
    GradientChunk(workspaces_[static_cast<std::size_t>(c)], w, begin, end, with_gradient);
  });
  // Fixed-order reduction over chunks.
  double sse = workspaces_[0].sse;
  for (int c = 1; c < chunks; ++c) sse += workspaces_[static_cast<std::size_t>(c)].sse;
  Vector& sum = workspaces_[0].gradient;
  if (with_gradient) {
    for (int c = 1; c < chunks; ++c) sum += workspaces_[static_cast<std::size_t>(c)].gradient;
  }
  const double m = static_cast<double>(num_residuals());
  const double p = static_cast<double>(num_parameters_);
  const double r = regularization_;
  last_mse_ = sse / m;
  const double msw = r > 0.0 ? x.squaredNorm() / p : 0.0;
  // MATLAB performParam.regularization: perf = (1 - r) mse + r msw.
  *cost = (1.0 - r) * last_mse_ + r * msw;
  if (with_gradient) {
    if (gradient->size() != num_parameters_) gradient->resize(num_parameters_);
    if (r > 0.0) {
      gradient->noalias() = (2.0 * (1.0 - r) / m) * sum + (2.0 * r / p) * x;
    } else {
      gradient->noalias() = (2.0 / m) * sum;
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
  Workspace& ws = workspaces_[0];
  const double* w = x.data();
  Forward(ws, w, sample, 1);
  const double se = BlockError(ws, sample, 1);
  const double m = static_cast<double>(spec_.num_outputs);
  const double p = static_cast<double>(num_parameters_);
  const double r = regularization_;
  const double msw = r > 0.0 ? x.squaredNorm() / p : 0.0;
  *cost = (1.0 - r) * se / m + r * msw;
  if (gradient != nullptr) {
    ws.gradient.setZero();
    OutputDeltas(ws, 1);
    Backward(ws, w, sample, 1, ws.gradient.data());
    if (gradient->size() != num_parameters_) gradient->resize(num_parameters_);
    if (r > 0.0) {
      gradient->noalias() = (2.0 * (1.0 - r) / m) * ws.gradient + (2.0 * r / p) * x;
    } else {
      gradient->noalias() = (2.0 / m) * ws.gradient;
    }
    if (!gradient->allFinite()) return false;
  }
  return std::isfinite(*cost);
}

void NetworkObjective::NormalEquationsChunk(Workspace& w, const double* x, Eigen::Index begin,
                                            Eigen::Index end, double* jt_j,
                                            double* jt_r) const {
  const Eigen::Index outputs = spec_.num_outputs;
  const Eigen::Index np = num_parameters_;
  const Eigen::Index nt = inputs_t_.rows();
  const Eigen::Index ld = w.jacobian.rows();
  using Column = Eigen::Map<const Eigen::ArrayXd>;
  // Pair index of a >= b in the packed lower triangle.
  const auto pair = [](Eigen::Index a, Eigen::Index b) { return a * (a + 1) / 2 + b; };
  const Eigen::Index h0 = layout_.front().rows;
  const Eigen::Index c0 = layout_.front().fan_in + 1;  // inputs and the bias's 1
  const Eigen::Index n0 = first_layer_columns_;
  if (first_layer_pairs_) w.pair_gram.setZero();
  w.sse = 0.0;
  for (Eigen::Index slice = begin; slice < end; slice += jacobian_block_size_) {
    const Eigen::Index slice_count = std::min(jacobian_block_size_, end - slice);
    // The slice is made of forward blocks; block b's rows are outputs * (b - slice) + k * count
    // + s for output k and sample s of the block.
    for (Eigen::Index b = slice; b < slice + slice_count; b += block_size_) {
      const Eigen::Index count = std::min(block_size_, slice + slice_count - b);
      const Eigen::Index row0 = outputs * (b - slice);
      Forward(w, x, b, count);
      w.sse += BlockError(w, b, count);
      const double* input = inputs_t_.data() + b;
      if (first_layer_pairs_) {
        // x_a x_c for c <= a <= n_in (x_{n_in} = 1) over the block's samples.
        const Eigen::Index local = b - slice;
        for (Eigen::Index a = 0; a < c0; ++a) {
          for (Eigen::Index c = 0; c <= a; ++c) {
            auto out = w.input_pairs.col(pair(a, c)).segment(local, count).array();
            if (a == c0 - 1 && c == c0 - 1) {
              out.setOnes();
            } else if (a == c0 - 1) {
              out = Column(input + c * nt, count);
            } else {
              out = Column(input + a * nt, count) * Column(input + c * nt, count);
            }
          }
        }
      }
      // One back-propagation per output k gives the Jacobian rows d y_k(s) / d w for all
      // samples s of the block.
      for (Eigen::Index k = 0; k < outputs; ++k) {
        const Eigen::Index row = row0 + k * count;
        for (Eigen::Index o = 0; o < outputs; ++o) {
          if (o == k) {
            w.deltas.back().col(o).head(count).setOnes();
            MultiplyByDerivative(layout_.back().activation, w.activations.back().col(o).data(),
                                 w.deltas.back().col(o).data(), count);
          } else {
            w.deltas.back().col(o).head(count).setZero();
          }
        }
        for (std::size_t l = layout_.size(); l-- > 0;) {
          const LayerLayout& layer = layout_[l];
          const double* previous = l == 0 ? input : w.activations[l - 1].data();
          const Eigen::Index previous_stride = l == 0 ? nt : block_size_;
          for (int j = 0; j < layer.rows; ++j) {
            const Column delta(w.deltas[l].data() + j * block_size_, count);
            for (int i = 0; i < layer.fan_in; ++i) {
              w.jacobian.col(layer.offset + j + Eigen::Index{i} * layer.rows)
                  .segment(row, count)
                  .array() = delta * Column(previous + i * previous_stride, count);
            }
            w.jacobian.col(layer.bias_offset() + j).segment(row, count).array() = delta;
            for (int i = 0; i < layer.shortcut_columns; ++i) {
              w.jacobian.col(layer.shortcut_offset() + j + Eigen::Index{i} * layer.rows)
                  .segment(row, count)
                  .array() = delta * Column(input + i * nt, count);
            }
          }
          if (l > 0) PropagateDelta(w, x, l, count);
        }
        if (first_layer_pairs_) {
          // sum over outputs of delta_a delta_c, c <= a < H, for the first layer.
          const Eigen::Index local = b - slice;
          for (Eigen::Index a = 0; a < h0; ++a) {
            const Column da(w.deltas[0].data() + a * block_size_, count);
            for (Eigen::Index c = 0; c <= a; ++c) {
              auto out = w.delta_pairs.col(pair(a, c)).segment(local, count).array();
              const Column dc(w.deltas[0].data() + c * block_size_, count);
              if (k == 0) {
                out = da * dc;
              } else {
                out += da * dc;
              }
            }
          }
        }
        w.flat_error.segment(row, count) = w.error.col(k).head(count);
      }
    }
    const Eigen::Index rows = outputs * slice_count;
    if (first_layer_pairs_) {
      // Columns [n0, P): their own lower triangle and their products with the first layer's;
      // the first layer's block from the pair products, scattered once per chunk below.
      const double* rest = w.jacobian.data() + n0 * ld;
      internal::SymmetricRankUpdate(np - n0, rows, rest, ld, jt_j + n0 + n0 * np, np);
      internal::TransposedMatrixProductAdd(np - n0, n0, rows, rest, ld, w.jacobian.data(), ld,
                                           jt_j + n0, np);
      internal::TransposedMatrixProductAdd(
          w.pair_gram.rows(), w.pair_gram.cols(), slice_count, w.delta_pairs.data(),
          w.delta_pairs.rows(), w.input_pairs.data(), w.input_pairs.rows(), w.pair_gram.data(),
          w.pair_gram.rows());
      internal::TransposedProductAdd(rows, np, w.jacobian.data(), ld, w.flat_error.data(), jt_r);
    } else if (use_blas_) {
      internal::SymmetricRankUpdate(np, rows, w.jacobian.data(), ld, jt_j, np);
      internal::TransposedProductAdd(rows, np, w.jacobian.data(), ld, w.flat_error.data(), jt_r);
    } else {
      const Eigen::Map<const Matrix, 0, Eigen::OuterStride<>> jacobian(
          w.jacobian.data(), rows, np, Eigen::OuterStride<>(ld));
      Eigen::Map<Vector>(jt_r, np).noalias() += jacobian.transpose() * w.flat_error.head(rows);
      Eigen::Map<Matrix>(jt_j, np, np).selfadjointView<Eigen::Lower>().rankUpdate(
          jacobian.transpose());
    }
  }
  if (first_layer_pairs_) {
    // Column j' + i' H, row j + i H >= it (parameter W(j, i), the bias at i = n_in).
    for (Eigen::Index ic = 0; ic < c0; ++ic) {
      for (Eigen::Index jc = 0; jc < h0; ++jc) {
        const Eigen::Index col = jc + ic * h0;
        double* out = jt_j + col * np;
        for (Eigen::Index ir = ic; ir < c0; ++ir) {
          const double* gram = w.pair_gram.data() + pair(ir, ic) * w.pair_gram.rows();
          for (Eigen::Index jr = ir == ic ? jc : 0; jr < h0; ++jr) {
            out[jr + ir * h0] += gram[jr >= jc ? pair(jr, jc) : pair(jc, jr)];
          }
        }
      }
    }
  }
}

bool NetworkObjective::EvaluateNormalEquations(const Eigen::Ref<const Vector>& x,
                                               double* sum_squared_residuals, Vector* jt_r,
                                               Matrix* jt_j) {
  const double* w = x.data();
  const Eigen::Index np = num_parameters_;
  if (jt_r->size() != np) jt_r->resize(np);
  if (jt_j->rows() != np || jt_j->cols() != np) jt_j->resize(np, np);
  const double p_work = static_cast<double>(np);
  const int chunks =
      Chunks(static_cast<double>(spec_.num_outputs) * (p_work * p_work / 10.0 + 2.0 * p_work));
  // Chunk 0 accumulates into the outputs; the others into their own accumulators (sized on
  // first use: only multi-threaded normal equations need them).
  for (int c = 1; c < chunks; ++c) {
    Workspace& ws = workspaces_[static_cast<std::size_t>(c)];
    if (ws.jt_j.rows() != np) ws.jt_j.resize(np, np);
    if (ws.jt_r.size() != np) ws.jt_r.resize(np);
  }
  RunChunks(chunks, [&](int c, Eigen::Index begin, Eigen::Index end) {
    Workspace& ws = workspaces_[static_cast<std::size_t>(c)];
    double* jj = c == 0 ? jt_j->data() : ws.jt_j.data();
    double* jr = c == 0 ? jt_r->data() : ws.jt_r.data();
    Eigen::Map<Matrix>(jj, np, np).triangularView<Eigen::Lower>().setZero();
    Eigen::Map<Vector>(jr, np).setZero();
    NormalEquationsChunk(ws, w, begin, end, jj, jr);
  });
  // Fixed-order reduction over chunks (lower triangles only).
  double sse = workspaces_[0].sse;
  for (int c = 1; c < chunks; ++c) {
    const Workspace& ws = workspaces_[static_cast<std::size_t>(c)];
    sse += ws.sse;
    *jt_r += ws.jt_r;
    jt_j->triangularView<Eigen::Lower>() += ws.jt_j;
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
