#include "propsense/train/activation.h"

#include <algorithm>
#include <cmath>

namespace propsense::train {
namespace {

constexpr Eigen::Index kChunk = 256;
using Chunk = Eigen::Array<double, kChunk, 1>;
using ChunkMap = Eigen::Map<Chunk, Eigen::Unaligned>;

// Cephes tanh.c (S. L. Moshier) rational approximation for |x| < 0.625:
//   tanh x = x + x^3 P(x^2) / Q(x^2).
constexpr double kTanhP0 = -9.64399179425052238628e-1;
constexpr double kTanhP1 = -9.92877231001918586564e1;
constexpr double kTanhP2 = -1.61468768441708447952e3;
constexpr double kTanhQ0 = 1.12811678491632931402e2;
constexpr double kTanhQ1 = 2.23548839060100448583e3;
constexpr double kTanhQ2 = 4.84406305325125486048e3;
constexpr double kTanhSmall = 0.625;

// tanh of one full chunk, in place. Both branches are evaluated for every lane (branch-free,
// vectorised); one division per element: |x| < 0.625: (x Q + x z P) / Q, else
// sign(x) (1 - e) / (1 + e) with e = exp(-2|x|) (tanh identity).
void TanhChunk(ChunkMap x) {
  const Chunk z = x.square();
  const Chunk e = (-2.0 * x.abs()).exp();
  const Chunk p = ((kTanhP0 * z + kTanhP1) * z + kTanhP2) * z;
  const Chunk q = ((z + kTanhQ0) * z + kTanhQ1) * z + kTanhQ2;
  const Eigen::Array<bool, kChunk, 1> small = x.abs() < kTanhSmall;
  const Chunk numerator = small.select(x * (q + p), (x < 0.0).select(e - 1.0, 1.0 - e));
  const Chunk denominator = small.select(q, 1.0 + e);
  x = numerator / denominator;
}

void LogisticChunk(ChunkMap x) { x = 1.0 / (1.0 + (-x).exp()); }

template <typename ChunkFunction>
void ForEachChunk(double* values, Eigen::Index count, ChunkFunction function) {
  Eigen::Index i = 0;
  for (; i + kChunk <= count; i += kChunk) function(ChunkMap(values + i));
  if (i < count) {
    // Tail: pad a stack chunk with zeros so the same vectorised kernel runs.
    Chunk tail = Chunk::Zero();
    const Eigen::Index rest = count - i;
    std::copy(values + i, values + count, tail.data());
    function(ChunkMap(tail.data()));
    std::copy(tail.data(), tail.data() + rest, values + i);
  }
}

bool IsContiguous(const Eigen::Ref<const Matrix>& m) {
  return m.cols() <= 1 || m.outerStride() == m.rows();
}

}  // namespace

std::string_view ToString(Activation activation) {
  switch (activation) {
    case Activation::kTanh: return "tansig";
    case Activation::kLogistic: return "logsig";
    case Activation::kLinear: return "purelin";
    case Activation::kRelu: return "relu";
    case Activation::kElliott: return "elliott";
  }
  return "unknown";
}

std::optional<Activation> ActivationFromString(std::string_view name) {
  if (name == "tansig" || name == "tanh") return Activation::kTanh;
  if (name == "logsig" || name == "logistic" || name == "sigmoid") return Activation::kLogistic;
  if (name == "purelin" || name == "linear" || name == "identity") return Activation::kLinear;
  if (name == "relu" || name == "poslin") return Activation::kRelu;
  if (name == "elliott" || name == "elliot") return Activation::kElliott;
  return std::nullopt;
}

double ActivationValue(Activation activation, double z) {
  switch (activation) {
    case Activation::kTanh: return std::tanh(z);
    case Activation::kLogistic: return 1.0 / (1.0 + std::exp(-z));
    case Activation::kLinear: return z;
    case Activation::kRelu: return z > 0.0 ? z : 0.0;
    case Activation::kElliott: return z / (1.0 + std::abs(z));  // Elliott (1993)
  }
  return z;
}

double ActivationDerivative(Activation activation, double z) {
  switch (activation) {
    case Activation::kTanh: {
      const double t = std::tanh(z);
      return 1.0 - t * t;
    }
    case Activation::kLogistic: {
      const double s = 1.0 / (1.0 + std::exp(-z));
      return s * (1.0 - s);
    }
    case Activation::kLinear: return 1.0;
    case Activation::kRelu: return z > 0.0 ? 1.0 : 0.0;
    case Activation::kElliott: {
      const double d = 1.0 + std::abs(z);
      return 1.0 / (d * d);
    }
  }
  return 1.0;
}

void FastTanh(double* values, Eigen::Index count) { ForEachChunk(values, count, TanhChunk); }

double FastTanh(double x) {
  FastTanh(&x, 1);
  return x;
}

void ApplyActivation(Activation activation, double* values, Eigen::Index count) {
  Eigen::Map<Eigen::ArrayXd> v(values, count);
  switch (activation) {
    case Activation::kTanh: FastTanh(values, count); return;
    case Activation::kLogistic: ForEachChunk(values, count, LogisticChunk); return;
    case Activation::kLinear: return;
    case Activation::kRelu: v = v.max(0.0); return;
    case Activation::kElliott: v = v / (1.0 + v.abs()); return;
  }
}

void MultiplyByDerivative(Activation activation, const double* outputs, double* deltas,
                          Eigen::Index count) {
  const Eigen::Map<const Eigen::ArrayXd> a(outputs, count);
  Eigen::Map<Eigen::ArrayXd> d(deltas, count);
  switch (activation) {
    case Activation::kTanh: d *= 1.0 - a.square(); return;
    case Activation::kLogistic: d *= a * (1.0 - a); return;
    case Activation::kLinear: return;
    case Activation::kRelu: d = (a > 0.0).select(d, 0.0); return;
    case Activation::kElliott: d *= (1.0 - a.abs()).square(); return;
  }
}

void ApplyActivation(Activation activation, Eigen::Ref<Matrix> values) {
  if (IsContiguous(values)) {
    ApplyActivation(activation, values.data(), values.size());
    return;
  }
  for (Eigen::Index j = 0; j < values.cols(); ++j) {
    ApplyActivation(activation, values.col(j).data(), values.rows());
  }
}

void MultiplyByDerivative(Activation activation, const Eigen::Ref<const Matrix>& outputs,
                          Eigen::Ref<Matrix> deltas) {
  if (IsContiguous(outputs) && IsContiguous(deltas)) {
    MultiplyByDerivative(activation, outputs.data(), deltas.data(), deltas.size());
    return;
  }
  for (Eigen::Index j = 0; j < deltas.cols(); ++j) {
    MultiplyByDerivative(activation, outputs.col(j).data(), deltas.col(j).data(), deltas.rows());
  }
}

}  // namespace propsense::train
