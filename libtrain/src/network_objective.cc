#include "propsense/train/network_objective.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "propsense/train/error.h"

namespace propsense::train {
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

  Eigen::Index widest = spec_.num_inputs;
  for (const LayerLayout& layer : layout_) widest = std::max<Eigen::Index>(widest, layer.rows);
  AllocateWorkspace(std::clamp<Eigen::Index>(kBlockDoubles / widest, 8, 1024));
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
    activations_.emplace_back(layer.rows, block_size_);
    deltas_.emplace_back(layer.rows, block_size_);
  }
  error_.resize(spec_.num_outputs, block_size_);
  gradient_.resize(num_parameters_);
  jacobian_t_.resize(num_parameters_, spec_.num_outputs * jacobian_block_size_);
  flat_error_.resize(spec_.num_outputs * jacobian_block_size_);
}

Eigen::Index NetworkObjective::num_parameters() const { return num_parameters_; }
Eigen::Index NetworkObjective::num_residuals() const {
  return targets_.rows() * targets_.cols();
}
Eigen::Index NetworkObjective::num_samples() const { return inputs_.cols(); }
const Matrix& NetworkObjective::inputs() const { return inputs_; }
const Matrix& NetworkObjective::targets() const { return targets_; }

void NetworkObjective::Forward(const double* x, Eigen::Index begin, Eigen::Index count) {
  const ConstMap input(inputs_.data() + begin * inputs_.rows(), inputs_.rows(), count);
  for (std::size_t l = 0; l < layout_.size(); ++l) {
    const LayerLayout& layer = layout_[l];
    const ConstMap w(x + layer.offset, layer.rows, layer.fan_in);
    const Eigen::Map<const Vector> b(x + layer.bias_offset(), layer.rows);
    MutableMap a(activations_[l].data(), layer.rows, count);
    if (l == 0) {
      a.noalias() = w * input;
    } else {
      const ConstMap previous(activations_[l - 1].data(), layout_[l - 1].rows, count);
      a.noalias() = w * previous;
    }
    a.colwise() += b;
    if (layer.shortcut_columns > 0) {
      const ConstMap s(x + layer.shortcut_offset(), layer.rows, layer.shortcut_columns);
      a.noalias() += s * input;
    }
    ApplyActivation(layer.activation, a.data(), a.size());
  }
}

double NetworkObjective::BlockError(Eigen::Index begin, Eigen::Index count) {
  const Eigen::Index outputs = spec_.num_outputs;
  MutableMap e(error_.data(), outputs, count);
  e = ConstMap(activations_.back().data(), outputs, count) -
      ConstMap(targets_.data() + begin * outputs, outputs, count);
  return e.squaredNorm();
}

void NetworkObjective::Backward(const double* x, Eigen::Index begin, Eigen::Index count,
                                double* gradient) {
  const ConstMap input(inputs_.data() + begin * inputs_.rows(), inputs_.rows(), count);
  for (std::size_t l = layout_.size(); l-- > 0;) {
    const LayerLayout& layer = layout_[l];
    const ConstMap delta(deltas_[l].data(), layer.rows, count);
    MutableMap gw(gradient + layer.offset, layer.rows, layer.fan_in);
    Eigen::Map<Vector> gb(gradient + layer.bias_offset(), layer.rows);
    if (l == 0) {
      gw.noalias() += delta * input.transpose();
    } else {
      const ConstMap previous(activations_[l - 1].data(), layout_[l - 1].rows, count);
      gw.noalias() += delta * previous.transpose();
    }
    gb.noalias() += delta.rowwise().sum();
    if (layer.shortcut_columns > 0) {
      MutableMap gs(gradient + layer.shortcut_offset(), layer.rows, layer.shortcut_columns);
      gs.noalias() += delta * input.transpose();
    }
    if (l > 0) {
      const LayerLayout& below = layout_[l - 1];
      const ConstMap w(x + layer.offset, layer.rows, layer.fan_in);
      MutableMap delta_below(deltas_[l - 1].data(), below.rows, count);
      delta_below.noalias() = w.transpose() * delta;
      MultiplyByDerivative(below.activation, activations_[l - 1].data(), delta_below.data(),
                           delta_below.size());
    }
  }
}

bool NetworkObjective::Evaluate(const Eigen::Ref<const Vector>& x, double* cost,
                                Vector* gradient) {
  const double* w = x.data();
  const Eigen::Index n = inputs_.cols();
  const Eigen::Index outputs = spec_.num_outputs;
  if (gradient != nullptr) gradient_.setZero();
  double sse = 0.0;
  for (Eigen::Index begin = 0; begin < n; begin += block_size_) {
    const Eigen::Index count = std::min(block_size_, n - begin);
    Forward(w, begin, count);
    sse += BlockError(begin, count);
    if (gradient != nullptr) {
      MutableMap delta(deltas_.back().data(), outputs, count);
      delta = MutableMap(error_.data(), outputs, count);
      MultiplyByDerivative(layout_.back().activation, activations_.back().data(), delta.data(),
                           delta.size());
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
  const Eigen::Index outputs = spec_.num_outputs;
  Forward(w, sample, 1);
  const double se = BlockError(sample, 1);
  const double m = static_cast<double>(outputs);
  const double p = static_cast<double>(num_parameters_);
  const double r = regularization_;
  const double msw = r > 0.0 ? x.squaredNorm() / p : 0.0;
  *cost = (1.0 - r) * se / m + r * msw;
  if (gradient != nullptr) {
    gradient_.setZero();
    MutableMap delta(deltas_.back().data(), outputs, 1);
    delta = MutableMap(error_.data(), outputs, 1);
    MultiplyByDerivative(layout_.back().activation, activations_.back().data(), delta.data(),
                         outputs);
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
  if (jt_r->size() != np) jt_r->resize(np);
  if (jt_j->rows() != np || jt_j->cols() != np) jt_j->resize(np, np);
  jt_r->setZero();
  jt_j->setZero();
  double sse = 0.0;
  for (Eigen::Index begin = 0; begin < n; begin += jacobian_block_size_) {
    const Eigen::Index count = std::min(jacobian_block_size_, n - begin);
    const Eigen::Index columns = outputs * count;
    Forward(w, begin, count);
    sse += BlockError(begin, count);
    const ConstMap input(inputs_.data() + begin * inputs_.rows(), inputs_.rows(), count);
    // One back-propagation per output k gives the Jacobian rows d y_k(s) / d w of all samples
    // s of the block; they are stored transposed, as columns k * count + s of jacobian_t_.
    for (Eigen::Index k = 0; k < outputs; ++k) {
      MutableMap seed(deltas_.back().data(), outputs, count);
      seed.setZero();
      seed.row(k).setOnes();
      MultiplyByDerivative(layout_.back().activation, activations_.back().data(), seed.data(),
                           seed.size());
      for (std::size_t l = layout_.size(); l-- > 0;) {
        const LayerLayout& layer = layout_[l];
        const ConstMap delta(deltas_[l].data(), layer.rows, count);
        const double* previous_data = l == 0 ? input.data() : activations_[l - 1].data();
        const ConstMap previous(previous_data, layer.fan_in, count);
        for (int j = 0; j < layer.fan_in; ++j) {
          jacobian_t_.block(layer.offset + Eigen::Index{j} * layer.rows, k * count, layer.rows,
                            count) = delta.array().rowwise() * previous.row(j).array();
        }
        jacobian_t_.block(layer.bias_offset(), k * count, layer.rows, count) = delta;
        for (int j = 0; j < layer.shortcut_columns; ++j) {
          jacobian_t_.block(layer.shortcut_offset() + Eigen::Index{j} * layer.rows, k * count,
                            layer.rows, count) = delta.array().rowwise() * input.row(j).array();
        }
        if (l > 0) {
          const LayerLayout& below = layout_[l - 1];
          const ConstMap wl(w + layer.offset, layer.rows, layer.fan_in);
          MutableMap delta_below(deltas_[l - 1].data(), below.rows, count);
          delta_below.noalias() = wl.transpose() * delta;
          MultiplyByDerivative(below.activation, activations_[l - 1].data(), delta_below.data(),
                               delta_below.size());
        }
      }
      flat_error_.segment(k * count, count) =
          ConstMap(error_.data(), outputs, count).row(k).transpose();
    }
    const ConstMap jt(jacobian_t_.data(), np, columns);
    jt_r->noalias() += jt * flat_error_.head(columns);
    jt_j->selfadjointView<Eigen::Lower>().rankUpdate(jt);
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
