// Vectorised tanh kernel body, included by activation.cc once per instruction set with
//   PROPSENSE_TANH_NAME   function name
//   PROPSENSE_TANH_TARGET GCC target string ("sse2", "avx2,fma", "avx512f")
//   PROPSENSE_TANH_WIDTH  doubles per vector (2, 4, 8)
// The AVX2 and AVX-512 variants let the compiler contract multiply-adds into FMA (about 8 %
// faster end to end); results then differ from the SSE2 variant by at most a few ulp, each
// variant staying within kFastTanhMaxUlp of std::tanh (tested).
//
// Method. With t = -2|x| = n ln2 + r (|r| <= ln2 / 2) and the Cephes exp.c Pade form
// (S. L. Moshier) exp(r) = (Q(r^2) + r P(r^2)) / (Q(r^2) - r P(r^2)), s = 2^n:
//   expm1(t) = N / D,  N = (s - 1) Q + (s + 1) r P,  D = Q - r P,
//   tanh|x| = -expm1(t) / (2 + expm1(t)) = -N / (2 D + N)        (tanh z = -expm1(-2z)/(2+expm1(-2z)))
//           = ((1 - s) Q - (1 + s) r P) / ((1 + s) Q - (1 - s) r P),
// evaluated with Q = 2 + q_small so that the leading terms 2 (1 -+ s) are exact: for n = 0 the
// numerator is exactly -2 r P (full relative accuracy near 0). One division, no branch; the sign
// of x is copied onto the result at the end.
__attribute__((target(PROPSENSE_TANH_TARGET))) void
PROPSENSE_TANH_NAME(double* values, Eigen::Index count) {
  typedef double V __attribute__((vector_size(PROPSENSE_TANH_WIDTH * 8)));
  typedef long long I __attribute__((vector_size(PROPSENSE_TANH_WIDTH * 8)));
  constexpr Eigen::Index kWidth = PROPSENSE_TANH_WIDTH;
  const V zero = V{} + 0.0;
  const V exp_floor = zero - 708.0;
  const V round_magic = zero + 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const I sign_mask = I{} + static_cast<long long>(0x8000000000000000ULL);
  double tail[kWidth];
  for (Eigen::Index i = 0; i < count; i += kWidth) {
    const bool partial = i + kWidth > count;
    double* source = values + i;
    if (partial) {
      for (Eigen::Index k = 0; k < kWidth; ++k) tail[k] = i + k < count ? values[i + k] : 0.0;
      source = tail;
    }
    V x;
    __builtin_memcpy(&x, source, sizeof(V));
    I x_bits;
    __builtin_memcpy(&x_bits, &x, sizeof(V));
    const I sign = x_bits & sign_mask;
    const I abs_bits = x_bits & ~sign_mask;
    V ax;
    __builtin_memcpy(&ax, &abs_bits, sizeof(V));
    // t = -2|x| clamped to [-708, 0] (NaN passes through the comparison).
    V t = -2.0 * ax;
    t = t < exp_floor ? exp_floor : t;
    V n = t * kLog2e + round_magic;
    I n_bits;
    __builtin_memcpy(&n_bits, &n, sizeof(V));
    n = n - round_magic;
    const V r = (t - n * kExpC1) - n * kExpC2;
    const V rr = r * r;
    const V rp = ((kExpP0 * rr + kExpP1) * rr + kExpP2) * r;
    // Q = 2 + q_small (kExpQ3 = 2 to 1e-19); keeping the exact 2 apart avoids rounding Q.
    const V q_small = ((kExpQ0 * rr + kExpQ1) * rr + kExpQ2) * rr;
    // s = 2^n: the low bits of n_bits hold n in two's complement; shifting drops the magic.
    const I s_bits = (n_bits + 1023) << 52;
    V s;
    __builtin_memcpy(&s, &s_bits, sizeof(V));
    const V a = 1.0 - s;  // exact for n >= -53 (s is a power of 2)
    const V b = 1.0 + s;
    // -N = (1 - s) Q - (1 + s) r P and 2 D + N = (1 + s) Q - (1 - s) r P, each as an exact
    // constant 2 (1 -+ s) plus small terms (for n = 0: -N = -2 r P, no cancellation).
    const V minus_numerator = 2.0 * a + (a * q_small - b * rp);
    const V denominator = 2.0 * b + (b * q_small - a * rp);
    const V magnitude = minus_numerator / denominator;
    I y_bits;
    __builtin_memcpy(&y_bits, &magnitude, sizeof(V));
    y_bits = y_bits | sign;
    if (partial) {
      __builtin_memcpy(tail, &y_bits, sizeof(V));
      for (Eigen::Index k = 0; i + k < count; ++k) values[i + k] = tail[k];
    } else {
      __builtin_memcpy(values + i, &y_bits, sizeof(V));
    }
  }
}
