#include "internal/damped_solve.h"

#include <limits>

#include "internal/blas.h"

namespace propsense::train::internal {

bool DampedSolverHasLapack() { return kHaveBlas; }

DampedFactorisation ChooseDampedFactorisation(Eigen::Index n, bool use_lapack) {
  return use_lapack && kHaveBlas && n >= kLapackMinUnknowns ? DampedFactorisation::kLapackPotrf
                                                            : DampedFactorisation::kEigenLlt;
}

DampedSolver::DampedSolver(Eigen::Index n, DampedFactorisation factorisation)
    : factorisation_(kHaveBlas ? factorisation : DampedFactorisation::kEigenLlt),
      matrix_(Matrix::Zero(n, n)),
      llt_(factorisation_ == DampedFactorisation::kEigenLlt ? n : 0),
      ldlt_(n) {
  // One OpenBLAS thread: the factor's rounding must not depend on the machine's core count.
  if (factorisation_ == DampedFactorisation::kLapackPotrf) UseOneBlasThread();
}

void DampedSolver::CopyDampedLower(const Eigen::Ref<const Matrix>& a, double a_scale,
                                   double damping) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    matrix_.col(j).tail(n - j) = a_scale * a.col(j).tail(n - j);
    matrix_(j, j) += damping;
  }
}

bool DampedSolver::Solve(const Eigen::Ref<const Matrix>& a, double a_scale, double damping,
                         const Eigen::Ref<const Vector>& b, Vector* step) {
  last_used_ldlt_ = false;
  if (factorisation_ == DampedFactorisation::kLapackPotrf) {
    const Eigen::Index n = a.rows();
    CopyDampedLower(a, a_scale, damping);
    if (CholeskyFactorLower(n, matrix_.data(), n) == 0) {
      *step = b;
      CholeskySolveLower(n, matrix_.data(), n, step->data());
      *step = -*step;
      return step->allFinite();
    }
    // dpotrf left a partial factor in the lower triangle: copy again for LDL^T, which reads
    // only the lower triangle.
    CopyDampedLower(a, a_scale, damping);
  } else {
    matrix_ = a_scale * a;
    matrix_.diagonal().array() += damping;
    llt_.compute(matrix_);
    if (llt_.info() == Eigen::Success) {
      *step = -llt_.solve(b);
      return step->allFinite();
    }
  }
  last_used_ldlt_ = true;
  ldlt_.compute(matrix_);
  if (ldlt_.info() != Eigen::Success) return false;
  *step = -ldlt_.solve(b);
  return step->allFinite();
}

double DampedSolver::TraceOfDampedInverse(const Eigen::Ref<const Matrix>& a, double a_scale,
                                          double damping) {
  last_used_ldlt_ = false;
  const Eigen::Index n = a.rows();
  if (factorisation_ == DampedFactorisation::kLapackPotrf) {
    CopyDampedLower(a, a_scale, damping);
    if (CholeskyFactorLower(n, matrix_.data(), n) == 0) {
      if (TriangularInverseLower(n, matrix_.data(), n) != 0) {
        return std::numeric_limits<double>::quiet_NaN();
      }
      // M = L L^T: tr(M^{-1}) = tr(L^{-T} L^{-1}) = ||L^{-1}||_F^2, the squares of the lower
      // triangle (half the work of dpotri, a sixth of dpotrs on the identity).
      double trace = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) trace += matrix_.col(j).tail(n - j).squaredNorm();
      return trace;
    }
    CopyDampedLower(a, a_scale, damping);
  } else {
    matrix_ = a_scale * a;
    matrix_.diagonal().array() += damping;
    const Matrix identity = Matrix::Identity(n, n);
    llt_.compute(matrix_);
    if (llt_.info() == Eigen::Success) return Matrix(llt_.solve(identity)).trace();
  }
  last_used_ldlt_ = true;
  const Matrix identity = Matrix::Identity(n, n);
  ldlt_.compute(matrix_);
  if (ldlt_.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return Matrix(ldlt_.solve(identity)).trace();
}

}  // namespace propsense::train::internal
