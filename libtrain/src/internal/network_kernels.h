#pragma once
// Internal: SIMD dense-layer kernels for the network objective, compiled for SSE2, AVX2+FMA and
// AVX-512F and chosen once at start-up from the CPU (the library itself is built for the
// baseline instruction set). See dense_kernel.inc for the data layout.
#include <Eigen/Core>

namespace propsense::train::internal {

using DenseKernel = void (*)(const double* w, Eigen::Index w_row_step, Eigen::Index w_col_step,
                             const double* bias, int rows, int cols, const double* in,
                             Eigen::Index in_stride, double* out, Eigen::Index out_stride,
                             Eigen::Index count, bool accumulate);
using OuterKernel = void (*)(const double* d, Eigen::Index d_stride, int rows, const double* a,
                             Eigen::Index a_stride, int cols, Eigen::Index count, double* g,
                             double* g_bias);

struct DenseKernels {
  DenseKernel dense;
  OuterKernel outer;
  const char* name;
};

// The kernels for this CPU.
const DenseKernels& SelectedDenseKernels();

}  // namespace propsense::train::internal
