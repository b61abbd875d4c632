// Dense-layer kernels on blocks of samples (no argument may alias another: __restrict__), included by network_kernels.h once per instruction
// set with PROPSENSE_KERNEL_SUFFIX, PROPSENSE_KERNEL_TARGET and PROPSENSE_KERNEL_WIDTH (doubles
// per vector). Activations are stored neuron by neuron: neuron j's values for the `count`
// samples of a block are contiguous at base + j * stride, so SIMD lanes run over samples.

#define PROPSENSE_CAT2(a, b) a##b
#define PROPSENSE_CAT(a, b) PROPSENSE_CAT2(a, b)

// out_j(s) = [accumulate ? out_j(s) : bias_j (0 if bias is null)] + sum_i W(j, i) in_i(s)
// for j < rows, i < cols, s < count, where W(j, i) = w[j * w_row_step + i * w_col_step].
__attribute__((target(PROPSENSE_KERNEL_TARGET))) void PROPSENSE_CAT(Dense, PROPSENSE_KERNEL_SUFFIX)(
    const double* __restrict__ w, Eigen::Index w_row_step, Eigen::Index w_col_step,
    const double* __restrict__ bias, int rows, int cols, const double* __restrict__ in,
    Eigen::Index in_stride, double* __restrict__ out, Eigen::Index out_stride, Eigen::Index count,
    bool accumulate) {
  typedef double V __attribute__((vector_size(PROPSENSE_KERNEL_WIDTH * 8)));
  constexpr Eigen::Index kW = PROPSENSE_KERNEL_WIDTH;
  const Eigen::Index vector_end = count - count % kW;
  int j = 0;
  for (; j + 4 <= rows; j += 4) {
    double* o0 = out + (j + 0) * out_stride;
    double* o1 = out + (j + 1) * out_stride;
    double* o2 = out + (j + 2) * out_stride;
    double* o3 = out + (j + 3) * out_stride;
    const double b0 = bias != nullptr ? bias[j + 0] : 0.0;
    const double b1 = bias != nullptr ? bias[j + 1] : 0.0;
    const double b2 = bias != nullptr ? bias[j + 2] : 0.0;
    const double b3 = bias != nullptr ? bias[j + 3] : 0.0;
    if (cols <= 2 && !accumulate) {
      // Narrow layers (2 inputs; back-propagation from 1 output): weights stay in registers.
      const double* w0 = w + j * w_row_step;
      const V w00 = V{} + w0[0], w10 = V{} + w0[w_row_step];
      const V w20 = V{} + w0[2 * w_row_step], w30 = V{} + w0[3 * w_row_step];
      const double* w1 = w0 + w_col_step;
      const V w01 = cols == 2 ? V{} + w1[0] : V{};
      const V w11 = cols == 2 ? V{} + w1[w_row_step] : V{};
      const V w21 = cols == 2 ? V{} + w1[2 * w_row_step] : V{};
      const V w31 = cols == 2 ? V{} + w1[3 * w_row_step] : V{};
      const double* in1 = cols == 2 ? in + in_stride : in;
      for (Eigen::Index s = 0; s < vector_end; s += kW) {
        V x0, x1;
        __builtin_memcpy(&x0, in + s, sizeof(V));
        __builtin_memcpy(&x1, in1 + s, sizeof(V));
        const V a0 = b0 + w00 * x0 + w01 * x1;
        const V a1 = b1 + w10 * x0 + w11 * x1;
        const V a2 = b2 + w20 * x0 + w21 * x1;
        const V a3 = b3 + w30 * x0 + w31 * x1;
        __builtin_memcpy(o0 + s, &a0, sizeof(V));
        __builtin_memcpy(o1 + s, &a1, sizeof(V));
        __builtin_memcpy(o2 + s, &a2, sizeof(V));
        __builtin_memcpy(o3 + s, &a3, sizeof(V));
      }
      continue;
    }
    for (Eigen::Index s = 0; s < vector_end; s += kW) {
      V a0, a1, a2, a3;
      if (accumulate) {
        __builtin_memcpy(&a0, o0 + s, sizeof(V));
        __builtin_memcpy(&a1, o1 + s, sizeof(V));
        __builtin_memcpy(&a2, o2 + s, sizeof(V));
        __builtin_memcpy(&a3, o3 + s, sizeof(V));
      } else {
        a0 = V{} + b0;
        a1 = V{} + b1;
        a2 = V{} + b2;
        a3 = V{} + b3;
      }
      for (int i = 0; i < cols; ++i) {
        V x;
        __builtin_memcpy(&x, in + i * in_stride + s, sizeof(V));
        const double* wi = w + i * w_col_step + j * w_row_step;
        a0 += wi[0] * x;
        a1 += wi[w_row_step] * x;
        a2 += wi[2 * w_row_step] * x;
        a3 += wi[3 * w_row_step] * x;
      }
      __builtin_memcpy(o0 + s, &a0, sizeof(V));
      __builtin_memcpy(o1 + s, &a1, sizeof(V));
      __builtin_memcpy(o2 + s, &a2, sizeof(V));
      __builtin_memcpy(o3 + s, &a3, sizeof(V));
    }
  }
  for (; j < rows; ++j) {
    double* o = out + j * out_stride;
    const double b = bias != nullptr ? bias[j] : 0.0;
    for (Eigen::Index s = 0; s < vector_end; s += kW) {
      V a;
      if (accumulate) {
        __builtin_memcpy(&a, o + s, sizeof(V));
      } else {
        a = V{} + b;
      }
      for (int i = 0; i < cols; ++i) {
        V x;
        __builtin_memcpy(&x, in + i * in_stride + s, sizeof(V));
        a += w[i * w_col_step + j * w_row_step] * x;
      }
      __builtin_memcpy(o + s, &a, sizeof(V));
    }
  }
  // Ragged tail of the block, scalar.
  for (Eigen::Index s = vector_end; s < count; ++s) {
    for (int jj = 0; jj < rows; ++jj) {
      double a = accumulate ? out[jj * out_stride + s] : (bias != nullptr ? bias[jj] : 0.0);
      for (int i = 0; i < cols; ++i) a += w[i * w_col_step + jj * w_row_step] * in[i * in_stride + s];
      out[jj * out_stride + s] = a;
    }
  }
}

// g[j + i * rows] += sum_s d_j(s) a_i(s) for j < rows, i < cols, and, when g_bias is not null,
// g_bias[j] += sum_s d_j(s): the weight and bias gradients of one layer over a block.
__attribute__((target(PROPSENSE_KERNEL_TARGET))) void PROPSENSE_CAT(Outer, PROPSENSE_KERNEL_SUFFIX)(
    const double* __restrict__ d, Eigen::Index d_stride, int rows, const double* __restrict__ a,
    Eigen::Index a_stride, int cols, Eigen::Index count, double* __restrict__ g,
    double* __restrict__ g_bias) {
  typedef double V __attribute__((vector_size(PROPSENSE_KERNEL_WIDTH * 8)));
  constexpr Eigen::Index kW = PROPSENSE_KERNEL_WIDTH;
  const Eigen::Index vector_end = count - count % kW;
  int j0 = 0;
  if (cols <= 3) {
    // Narrow layers: four neurons at a time share every input load.
    for (; j0 + 4 <= rows; j0 += 4) {
      const double* d0 = d + (j0 + 0) * d_stride;
      const double* d1 = d + (j0 + 1) * d_stride;
      const double* d2 = d + (j0 + 2) * d_stride;
      const double* d3 = d + (j0 + 3) * d_stride;
      for (int i = 0; i <= cols; ++i) {  // i == cols: the bias (a column of ones)
        if (i == cols && g_bias == nullptr) break;
        const double* xi = i < cols ? a + i * a_stride : nullptr;
        V s0 = V{}, s1 = V{}, s2 = V{}, s3 = V{};
        for (Eigen::Index s = 0; s < vector_end; s += kW) {
          V v0, v1, v2, v3, x;
          __builtin_memcpy(&v0, d0 + s, sizeof(V));
          __builtin_memcpy(&v1, d1 + s, sizeof(V));
          __builtin_memcpy(&v2, d2 + s, sizeof(V));
          __builtin_memcpy(&v3, d3 + s, sizeof(V));
          if (xi != nullptr) {
            __builtin_memcpy(&x, xi + s, sizeof(V));
            s0 += v0 * x;
            s1 += v1 * x;
            s2 += v2 * x;
            s3 += v3 * x;
          } else {
            s0 += v0;
            s1 += v1;
            s2 += v2;
            s3 += v3;
          }
        }
        double t0 = 0.0, t1 = 0.0, t2 = 0.0, t3 = 0.0;
        for (Eigen::Index k = 0; k < kW; ++k) {
          t0 += s0[k];
          t1 += s1[k];
          t2 += s2[k];
          t3 += s3[k];
        }
        for (Eigen::Index s = vector_end; s < count; ++s) {
          const double x = xi != nullptr ? xi[s] : 1.0;
          t0 += d0[s] * x;
          t1 += d1[s] * x;
          t2 += d2[s] * x;
          t3 += d3[s] * x;
        }
        double* target = i < cols ? g + i * rows + j0 : g_bias + j0;
        target[0] += t0;
        target[1] += t1;
        target[2] += t2;
        target[3] += t3;
      }
    }
  }
  for (int j = j0; j < rows; ++j) {
    const double* dj = d + j * d_stride;
    int i = 0;
    for (; i + 4 <= cols; i += 4) {
      const double* x0 = a + (i + 0) * a_stride;
      const double* x1 = a + (i + 1) * a_stride;
      const double* x2 = a + (i + 2) * a_stride;
      const double* x3 = a + (i + 3) * a_stride;
      V s0 = V{}, s1 = V{}, s2 = V{}, s3 = V{};
      for (Eigen::Index s = 0; s < vector_end; s += kW) {
        V dv, v0, v1, v2, v3;
        __builtin_memcpy(&dv, dj + s, sizeof(V));
        __builtin_memcpy(&v0, x0 + s, sizeof(V));
        __builtin_memcpy(&v1, x1 + s, sizeof(V));
        __builtin_memcpy(&v2, x2 + s, sizeof(V));
        __builtin_memcpy(&v3, x3 + s, sizeof(V));
        s0 += dv * v0;
        s1 += dv * v1;
        s2 += dv * v2;
        s3 += dv * v3;
      }
      double t0 = 0.0, t1 = 0.0, t2 = 0.0, t3 = 0.0;
      for (Eigen::Index k = 0; k < kW; ++k) {
        t0 += s0[k];
        t1 += s1[k];
        t2 += s2[k];
        t3 += s3[k];
      }
      for (Eigen::Index s = vector_end; s < count; ++s) {
        t0 += dj[s] * x0[s];
        t1 += dj[s] * x1[s];
        t2 += dj[s] * x2[s];
        t3 += dj[s] * x3[s];
      }
      g[j + (i + 0) * rows] += t0;
      g[j + (i + 1) * rows] += t1;
      g[j + (i + 2) * rows] += t2;
      g[j + (i + 3) * rows] += t3;
    }
    // Remaining columns two at a time, then one, then the bias (a column of ones).
    for (; i + 2 <= cols; i += 2) {
      const double* x0 = a + (i + 0) * a_stride;
      const double* x1 = a + (i + 1) * a_stride;
      V s0 = V{}, s1 = V{};
      for (Eigen::Index s = 0; s < vector_end; s += kW) {
        V dv, v0, v1;
        __builtin_memcpy(&dv, dj + s, sizeof(V));
        __builtin_memcpy(&v0, x0 + s, sizeof(V));
        __builtin_memcpy(&v1, x1 + s, sizeof(V));
        s0 += dv * v0;
        s1 += dv * v1;
      }
      double t0 = 0.0, t1 = 0.0;
      for (Eigen::Index k = 0; k < kW; ++k) {
        t0 += s0[k];
        t1 += s1[k];
      }
      for (Eigen::Index s = vector_end; s < count; ++s) {
        t0 += dj[s] * x0[s];
        t1 += dj[s] * x1[s];
      }
      g[j + (i + 0) * rows] += t0;
      g[j + (i + 1) * rows] += t1;
    }
    for (; i < cols; ++i) {
      const double* x0 = a + i * a_stride;
      V s0 = V{};
      for (Eigen::Index s = 0; s < vector_end; s += kW) {
        V dv, v0;
        __builtin_memcpy(&dv, dj + s, sizeof(V));
        __builtin_memcpy(&v0, x0 + s, sizeof(V));
        s0 += dv * v0;
      }
      double t0 = 0.0;
      for (Eigen::Index k = 0; k < kW; ++k) t0 += s0[k];
      for (Eigen::Index s = vector_end; s < count; ++s) t0 += dj[s] * x0[s];
      g[j + i * rows] += t0;
    }
    if (g_bias != nullptr) {
      V s0 = V{};
      for (Eigen::Index s = 0; s < vector_end; s += kW) {
        V dv;
        __builtin_memcpy(&dv, dj + s, sizeof(V));
        s0 += dv;
      }
      double t0 = 0.0;
      for (Eigen::Index k = 0; k < kW; ++k) t0 += s0[k];
      for (Eigen::Index s = vector_end; s < count; ++s) t0 += dj[s];
      g_bias[j] += t0;
    }
  }
}

#undef PROPSENSE_CAT
#undef PROPSENSE_CAT2
