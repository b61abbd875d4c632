#pragma once
// Internal: the two BLAS calls of the network objective's normal equations, or nothing when the
// library is built without a BLAS (CMake option PROPSENSE_BLAS; PROPSENSE_HAVE_BLAS is defined
// privately for libtrain only, so cblas.h never reaches a public header).
#include <string>

#if defined(PROPSENSE_HAVE_BLAS)
#include <mutex>

#include <cblas.h>
#endif

#include <Eigen/Core>

namespace propsense::train::internal {

#if defined(PROPSENSE_HAVE_BLAS)
inline constexpr bool kHaveBlas = true;

// OpenBLAS runs each call on one thread: our own chunks supply the parallelism and their
// fixed-order reduction decides the bits (an OpenBLAS thread split would change the summation
// order with the machine's core count). Process-wide, set once.
inline void UseOneBlasThread() {
  static std::once_flag once;
  std::call_once(once, [] { openblas_set_num_threads(1); });
}

inline std::string BlasName() {
  return std::string(openblas_get_config()) + " (core " + openblas_get_corename() + ")";
}

// Lower triangle of c (n x n, leading dimension ldc) += a^T a, a being k x n (leading dimension
// lda), column-major: dsyrk('L', 'T').
inline void SymmetricRankUpdate(Eigen::Index n, Eigen::Index k, const double* a, Eigen::Index lda,
                                double* c, Eigen::Index ldc) {
  cblas_dsyrk(CblasColMajor, CblasLower, CblasTrans, static_cast<blasint>(n),
              static_cast<blasint>(k), 1.0, a, static_cast<blasint>(lda), 1.0, c,
              static_cast<blasint>(ldc));
}

// y (n) += a^T x, a being m x n (leading dimension lda), column-major: dgemv('T').
inline void TransposedProductAdd(Eigen::Index m, Eigen::Index n, const double* a, Eigen::Index lda,
                                 const double* x, double* y) {
  cblas_dgemv(CblasColMajor, CblasTrans, static_cast<blasint>(m), static_cast<blasint>(n), 1.0, a,
              static_cast<blasint>(lda), x, 1, 1.0, y, 1);
}
// c (m x n, leading dimension ldc) += a^T b, a being k x m and b k x n (leading dimensions lda,
// ldb), column-major: dgemm('T', 'N').
inline void TransposedMatrixProductAdd(Eigen::Index m, Eigen::Index n, Eigen::Index k,
                                       const double* a, Eigen::Index lda, const double* b,
                                       Eigen::Index ldb, double* c, Eigen::Index ldc) {
  cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, static_cast<blasint>(m),
              static_cast<blasint>(n), static_cast<blasint>(k), 1.0, a, static_cast<blasint>(lda),
              b, static_cast<blasint>(ldb), 1.0, c, static_cast<blasint>(ldc));
}
#else
inline constexpr bool kHaveBlas = false;
inline void UseOneBlasThread() {}
inline std::string BlasName() { return "none"; }
inline void SymmetricRankUpdate(Eigen::Index, Eigen::Index, const double*, Eigen::Index, double*,
                                Eigen::Index) {}
inline void TransposedProductAdd(Eigen::Index, Eigen::Index, const double*, Eigen::Index,
                                 const double*, double*) {}
inline void TransposedMatrixProductAdd(Eigen::Index, Eigen::Index, Eigen::Index, const double*,
                                       Eigen::Index, const double*, Eigen::Index, double*,
                                       Eigen::Index) {}
#endif

}  // namespace propsense::train::internal
