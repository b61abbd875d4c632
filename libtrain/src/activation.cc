#include "propsense/train/activation.h"

#include <algorithm>
#include <cmath>

namespace propsense::train {
namespace {


// Cephes exp.c (S. L. Moshier) Pade coefficients and the split ln 2 = C1 + C2.
constexpr double kExpP0 = 1.26177193074810590878e-4;
constexpr double kExpP1 = 3.02994407707441961300e-2;
constexpr double kExpP2 = 9.99999999999999999910e-1;
constexpr double kExpQ0 = 3.00198505138664455042e-6;
constexpr double kExpQ1 = 2.52448340349684104192e-3;
constexpr double kExpQ2 = 2.27265548208155028766e-1;
constexpr double kExpQ3 = 2.00000000000000000009e0;
constexpr double kExpC1 = 6.93145751953125e-1;
constexpr double kExpC2 = 1.42860682030941723212e-6;
constexpr double kLog2e = 1.4426950408889634073599;

#define PROPSENSE_TANH_NAME TanhSse2
#define PROPSENSE_TANH_TARGET "sse2"
#define PROPSENSE_TANH_WIDTH 2
#include "internal/tanh_kernel.inc"
#undef PROPSENSE_TANH_NAME
#undef PROPSENSE_TANH_TARGET
#undef PROPSENSE_TANH_WIDTH

#define PROPSENSE_TANH_NAME TanhAvx2
#define PROPSENSE_TANH_TARGET "avx2,fma"
#define PROPSENSE_TANH_WIDTH 4
#include "internal/tanh_kernel.inc"
#undef PROPSENSE_TANH_NAME
#undef PROPSENSE_TANH_TARGET
#undef PROPSENSE_TANH_WIDTH

#define PROPSENSE_TANH_NAME TanhAvx512
#define PROPSENSE_TANH_TARGET "avx512f"
#define PROPSENSE_TANH_WIDTH 8
#include "internal/tanh_kernel.inc"
#undef PROPSENSE_TANH_NAME
#undef PROPSENSE_TANH_TARGET
#undef PROPSENSE_TANH_WIDTH

#define PROPSENSE_DERIVATIVE_NAME DerivativeSse2
#define PROPSENSE_DERIVATIVE_TARGET "sse2"
#define PROPSENSE_DERIVATIVE_WIDTH 2
#include "internal/derivative_kernel.inc"
#undef PROPSENSE_DERIVATIVE_NAME
#undef PROPSENSE_DERIVATIVE_TARGET
#undef PROPSENSE_DERIVATIVE_WIDTH

#define PROPSENSE_DERIVATIVE_NAME DerivativeAvx2
#define PROPSENSE_DERIVATIVE_TARGET "avx2"
#define PROPSENSE_DERIVATIVE_WIDTH 4
#include "internal/derivative_kernel.inc"
#undef PROPSENSE_DERIVATIVE_NAME
#undef PROPSENSE_DERIVATIVE_TARGET
#undef PROPSENSE_DERIVATIVE_WIDTH

#define PROPSENSE_DERIVATIVE_NAME DerivativeAvx512
#define PROPSENSE_DERIVATIVE_TARGET "avx512f"
#define PROPSENSE_DERIVATIVE_WIDTH 8
#include "internal/derivative_kernel.inc"
#undef PROPSENSE_DERIVATIVE_NAME
#undef PROPSENSE_DERIVATIVE_TARGET
#undef PROPSENSE_DERIVATIVE_WIDTH

using DerivativeKernel = void (*)(Activation, const double*, double*, Eigen::Index);
DerivativeKernel SelectDerivativeKernel() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return DerivativeAvx512;
  if (__builtin_cpu_supports("avx2")) return DerivativeAvx2;
  return DerivativeSse2;
}
// Function-local statics: safe even when called from another translation unit's static
// initialisers.
DerivativeKernel DerivativeKernelForCpu() {
  static const DerivativeKernel kernel = SelectDerivativeKernel();
  return kernel;
}

using TanhKernel = void (*)(double*, Eigen::Index);

// The widest kernel this CPU runs.
TanhKernel SelectTanhKernel() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return TanhAvx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return TanhAvx2;
  return TanhSse2;
}
TanhKernel TanhKernelForCpu() {
  static const TanhKernel kernel = SelectTanhKernel();
  return kernel;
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

void FastTanh(double* values, Eigen::Index count) { TanhKernelForCpu()(values, count); }

bool FastTanhKernelSupported(int kernel) {
  __builtin_cpu_init();
  if (kernel == 0) return true;
  if (kernel == 1) return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (kernel == 2) return __builtin_cpu_supports("avx512f");
  return false;
}

std::string_view FastTanhKernelName() {
  if (TanhKernelForCpu() == TanhAvx512) return "avx512f";
  if (TanhKernelForCpu() == TanhAvx2) return "avx2";
  return "sse2";
}

void FastTanhWithKernel(int kernel, double* values, Eigen::Index count) {
  if (kernel == 2) {
    TanhAvx512(values, count);
  } else if (kernel == 1) {
    TanhAvx2(values, count);
  } else {
    TanhSse2(values, count);
  }
}

double FastTanh(double x) {
  FastTanh(&x, 1);
  return x;
}

void ApplyActivation(Activation activation, double* values, Eigen::Index count) {
  Eigen::Map<Eigen::ArrayXd> v(values, count);
  switch (activation) {
    case Activation::kTanh: FastTanh(values, count); return;
    case Activation::kLogistic: v = 1.0 / (1.0 + (-v).exp()); return;
    case Activation::kLinear: return;
    case Activation::kRelu: v = v.max(0.0); return;
    case Activation::kElliott: v = v / (1.0 + v.abs()); return;
  }
}

void MultiplyByDerivative(Activation activation, const double* outputs, double* deltas,
                          Eigen::Index count) {
  switch (activation) {
    case Activation::kTanh:
    case Activation::kLogistic:
    case Activation::kElliott: DerivativeKernelForCpu()(activation, outputs, deltas, count); return;
    case Activation::kLinear: return;
    case Activation::kRelu:
      for (Eigen::Index i = 0; i < count; ++i) deltas[i] = outputs[i] > 0.0 ? deltas[i] : 0.0;
      return;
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
