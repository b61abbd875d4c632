// Vectorised tanh kernel body, included by activation.cc once per instruction set with
//   PROPSENSE_TANH_NAME   function name
//   PROPSENSE_TANH_TARGET GCC target string ("sse2", "avx2", "avx512f")
//   PROPSENSE_TANH_WIDTH  doubles per vector (2, 4, 8)
// Only basic IEEE operations are used (FMA contraction switched off for the function), so every
// instruction set gives bit-identical results.
//
// tanh x = x + x^3 P(x^2)/Q(x^2) for |x| < 0.625 (Cephes tanh.c, S. L. Moshier), else
// sign(x) (1 - e)/(1 + e) with e = exp(-2|x|) = 2^n (Q + P)/(Q - P) from the Cephes exp.c Pade
// form exp(r) = 1 + 2 r P(r^2)/(Q(r^2) - r P(r^2)), r = t - n ln 2. Both branches are computed
// for every lane and merged into ONE division: tanh = sign (D - N 2^n) / (D + N 2^n).
__attribute__((target(PROPSENSE_TANH_TARGET), optimize("fp-contract=off"))) void PROPSENSE_TANH_NAME(double* values,
                                                                      Eigen::Index count) {
  typedef double V __attribute__((vector_size(PROPSENSE_TANH_WIDTH * 8)));
  typedef long long I __attribute__((vector_size(PROPSENSE_TANH_WIDTH * 8)));
  constexpr Eigen::Index kWidth = PROPSENSE_TANH_WIDTH;
  const V zero = V{} + 0.0;
  const V one = zero + 1.0;
  const V small_limit = zero + kTanhSmall;
  const V exp_floor = zero - 708.0;
  const V round_magic = zero + 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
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
    const V ax = x < zero ? -x : x;
    // Small branch.
    const V z = x * x;
    const V p = ((kTanhP0 * z + kTanhP1) * z + kTanhP2) * z;
    const V q = ((z + kTanhQ0) * z + kTanhQ1) * z + kTanhQ2;
    // Large branch: t = -2|x| clamped to [-708, 0] (NaN passes through the comparison).
    V t = -2.0 * ax;
    t = t < exp_floor ? exp_floor : t;
    V n = t * kLog2e + round_magic;
    I n_bits;
    __builtin_memcpy(&n_bits, &n, sizeof(V));
    n = n - round_magic;
    const V r = (t - n * kExpC1) - n * kExpC2;
    const V rr = r * r;
    const V ep = ((kExpP0 * rr + kExpP1) * rr + kExpP2) * r;
    const V eq = ((kExpQ0 * rr + kExpQ1) * rr + kExpQ2) * rr + kExpQ3;
    // 2^n: the low bits of n_bits hold n in two's complement; shifting drops the magic.
    const I scale_bits = (n_bits + 1023) << 52;
    V scale;
    __builtin_memcpy(&scale, &scale_bits, sizeof(V));
    const V d = eq - ep;
    const V ns = (eq + ep) * scale;
    const V large_numerator = x < zero ? ns - d : d - ns;
    const V is_small = ax < small_limit ? one : zero;
    const V numerator = is_small != zero ? x * (q + p) : large_numerator;
    const V denominator = is_small != zero ? q : d + ns;
    const V y = numerator / denominator;
    if (partial) {
      __builtin_memcpy(tail, &y, sizeof(V));
      for (Eigen::Index k = 0; i + k < count; ++k) values[i + k] = tail[k];
    } else {
      __builtin_memcpy(values + i, &y, sizeof(V));
    }
  }
}
