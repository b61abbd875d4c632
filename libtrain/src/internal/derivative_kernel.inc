// deltas <- deltas .* f'(outputs) for tansig, logsig and elliott, included by activation.cc once
// per instruction set (PROPSENSE_DERIVATIVE_NAME / _TARGET / _WIDTH). Plain IEEE operations, no
// FMA contraction: bit-identical results for every instruction set.
__attribute__((target(PROPSENSE_DERIVATIVE_TARGET), optimize("fp-contract=off"))) void
PROPSENSE_DERIVATIVE_NAME(Activation activation, const double* outputs, double* deltas,
                          Eigen::Index count) {
  typedef double V __attribute__((vector_size(PROPSENSE_DERIVATIVE_WIDTH * 8)));
  constexpr Eigen::Index kWidth = PROPSENSE_DERIVATIVE_WIDTH;
  const Eigen::Index vector_end = count - count % kWidth;
  const V one = V{} + 1.0;
  const V zero = V{};
  for (Eigen::Index i = 0; i < vector_end; i += kWidth) {
    V a, d;
    __builtin_memcpy(&a, outputs + i, sizeof(V));
    __builtin_memcpy(&d, deltas + i, sizeof(V));
    if (activation == Activation::kTanh) {
      d = d * (one - a * a);
    } else if (activation == Activation::kLogistic) {
      d = d * (a * (one - a));
    } else {
      const V m = one - (a < zero ? -a : a);
      d = d * (m * m);
    }
    __builtin_memcpy(deltas + i, &d, sizeof(V));
  }
  for (Eigen::Index i = vector_end; i < count; ++i) {
    const double a = outputs[i];
    if (activation == Activation::kTanh) {
      deltas[i] = deltas[i] * (1.0 - a * a);
    } else if (activation == Activation::kLogistic) {
      deltas[i] = deltas[i] * (a * (1.0 - a));
    } else {
      const double m = 1.0 - (a < 0.0 ? -a : a);
      deltas[i] = deltas[i] * (m * m);
    }
  }
}
