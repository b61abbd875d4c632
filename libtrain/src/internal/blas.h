#pragma once
// Internal: the BLAS calls of the network objective's normal equations and the LAPACK calls of
// the damped Levenberg–Marquardt solve (damped_solve.cc), or nothing when the library is built
// without a BLAS (CMake option PROPSENSE_BLAS; PROPSENSE_HAVE_BLAS is defined
// privately for libtrain only, so cblas.h never reaches a public header).
#include <string>

#if defined(PROPSENSE_HAVE_BLAS)
#include <cstddef>
#include <mutex>

#include <cblas.h>

// LAPACK from the same OpenBLAS (Debian's libopenblas carries it; no LAPACKE needed). Fortran
// interface: every argument by pointer, and the hidden length of each character argument after
// the others (gfortran's convention, which the Fortran routines among them expect).
extern "C" {
void dpotrf_(const char* uplo, const blasint* n, double* a, const blasint* lda, blasint* info,
             std::size_t uplo_length);
void dpotrs_(const char* uplo, const blasint* n, const blasint* nrhs, const double* a,
             const blasint* lda, double* b, const blasint* ldb, blasint* info,
             std::size_t uplo_length);
void dtrtri_(const char* uplo, const char* diag, const blasint* n, double* a, const blasint* lda,
             blasint* info, std::size_t uplo_length, std::size_t diag_length);
}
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

// The lower triangle of a (n x n, leading dimension lda) replaced by its Cholesky factor L,
// a = L L^T (dpotrf 'L'). LAPACK's info: 0 = done; k > 0 = the leading minor of order k is not
// positive definite (a then holds a partial factor).
inline int CholeskyFactorLower(Eigen::Index n, double* a, Eigen::Index lda) {
  const blasint bn = static_cast<blasint>(n);
  const blasint blda = static_cast<blasint>(lda);
  blasint info = 0;
  dpotrf_("L", &bn, a, &blda, &info, 1);
  return static_cast<int>(info);
}

// b (n) := (L L^T)^{-1} b with L from CholeskyFactorLower (dpotrs 'L', one right-hand side).
inline void CholeskySolveLower(Eigen::Index n, const double* l, Eigen::Index lda, double* b) {
  const blasint bn = static_cast<blasint>(n);
  const blasint blda = static_cast<blasint>(lda);
  const blasint nrhs = 1;
  blasint info = 0;
  dpotrs_("L", &bn, &nrhs, l, &blda, b, &bn, &info, 1);
}

// The lower triangle of l (a non-singular lower-triangular n x n, leading dimension lda)
// replaced by L^{-1} (dtrtri 'L', 'N'). info as LAPACK's (k > 0: L(k, k) is zero).
inline int TriangularInverseLower(Eigen::Index n, double* l, Eigen::Index lda) {
  const blasint bn = static_cast<blasint>(n);
  const blasint blda = static_cast<blasint>(lda);
  blasint info = 0;
  dtrtri_("L", "N", &bn, l, &blda, &info, 1, 1);
  return static_cast<int>(info);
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
inline int CholeskyFactorLower(Eigen::Index, double*, Eigen::Index) { return -1; }
inline void CholeskySolveLower(Eigen::Index, const double*, Eigen::Index, double*) {}
inline int TriangularInverseLower(Eigen::Index, double*, Eigen::Index) { return -1; }
#endif

}  // namespace propsense::train::internal
