#pragma once
// Transfer functions of network neurons, applied element-wise to whole blocks of samples.
// Names follow MATLAB (tansig, logsig, purelin, poslin) with FANN/Proben1 aliases.
#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "propsense/train/objective.h"

namespace propsense::train {

enum class Activation { kTanh, kLogistic, kLinear, kRelu, kElliott };

// Canonical names "tansig" "logsig" "purelin" "relu" "elliott"; FromString also accepts
// "tanh" "logistic" "sigmoid" "linear" "identity" "poslin" "elliot" (case-sensitive).
std::string_view ToString(Activation activation);
std::optional<Activation> ActivationFromString(std::string_view name);

// Scalar reference values (std library functions; not for hot loops).
//   tansig  f = tanh(z)            f' = 1 - f^2
//   logsig  f = 1 / (1 + e^-z)     f' = f (1 - f)
//   purelin f = z                  f' = 1
//   relu    f = max(0, z)          f' = [z > 0]   (0 at z = 0)
//   elliott f = z / (1 + |z|)      f' = 1 / (1 + |z|)^2 = (1 - |f|)^2   (Elliott 1993; Proben1)
double ActivationValue(Activation activation, double z);
double ActivationDerivative(Activation activation, double z);

// In place: values <- f(values), for a whole block (vectorised; tansig and logsig use FastTanh).
void ApplyActivation(Activation activation, Eigen::Ref<Matrix> values);

// In place: deltas <- deltas .* f'(z), where f' is computed from the activation OUTPUTS
// outputs = f(z) (every supported f' is a function of f alone, see the table above).
void MultiplyByDerivative(Activation activation, const Eigen::Ref<const Matrix>& outputs,
                          Eigen::Ref<Matrix> deltas);

// Vectorised hyperbolic tangent of count contiguous doubles, in place.
// Method: tanh|x| = -expm1(-2|x|) / (2 + expm1(-2|x|)) with expm1 from the Cephes exp.c Pade
// form (S. L. Moshier) after reduction -2|x| = n ln2 + r, arranged so that one division per
// element suffices and small |x| keeps full relative accuracy (libtrain/src/internal/
// tanh_kernel.inc). SSE2, AVX2+FMA and AVX-512F kernels are chosen at start-up (the FMA ones may
// differ from SSE2 by a few ulp; results are deterministic on a given CPU). Accuracy: a
// first-order rounding analysis bounds the error by 8 ulp of the true tanh (tested against
// tanhl; measured max 3.4). kFastTanhMaxUlp is the empirical spec against std::tanh (itself up
// to ~2 ulp off; a 4M-point sweep of [0, 20] measured max 4.0, 99.99 % below 3), kept as a
// regression alarm (activation_test.cc). Exactly +-1 for |x| >~ 19.1; -0 and NaN propagate.
inline constexpr double kFastTanhMaxUlp = 4.0;
void FastTanh(double* values, Eigen::Index count);
double FastTanh(double x);
// The kernel FastTanh dispatches to on this CPU: "sse2", "avx2" or "avx512f" (chosen at
// start-up). Kernel 0 = sse2, 1 = avx2 (+fma), 2 = avx512f; for tests.
std::string_view FastTanhKernelName();
bool FastTanhKernelSupported(int kernel);
void FastTanhWithKernel(int kernel, double* values, Eigen::Index count);  // kernel must be supported

// Flat versions of ApplyActivation / MultiplyByDerivative on count contiguous doubles (the hot
// path of the network objective).
void ApplyActivation(Activation activation, double* values, Eigen::Index count);
void MultiplyByDerivative(Activation activation, const double* outputs, double* deltas,
                          Eigen::Index count);

}  // namespace propsense::train
