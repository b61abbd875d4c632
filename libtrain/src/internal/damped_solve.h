#pragma once
// Solves the damped normal equations (A + d I) x = -b of Levenberg–Marquardt steps by Cholesky,
// falling back to LDL^T when the Cholesky factorisation fails. The workspace is sized once.
#include <limits>

#include <Eigen/Cholesky>

#include "propsense/train/objective.h"

namespace propsense::train::internal {

class DampedSolver {
 public:
  explicit DampedSolver(Eigen::Index n) : matrix_(n, n), llt_(n), ldlt_(n) {}

  // *step = -(a + damping I)^{-1} b, a scaled by a_scale. false when the system is singular or
  // the step is not finite.
  bool Solve(const Eigen::Ref<const Matrix>& a, double a_scale, double damping,
             const Eigen::Ref<const Vector>& b, Vector* step) {
    matrix_ = a_scale * a;
    matrix_.diagonal().array() += damping;
    llt_.compute(matrix_);
    if (llt_.info() == Eigen::Success) {
      *step = -llt_.solve(b);
    } else {
      ldlt_.compute(matrix_);
      if (ldlt_.info() != Eigen::Success) return false;
      *step = -ldlt_.solve(b);
    }
    return step->allFinite();
  }

  // tr((a_scale a + damping I)^{-1}); NaN when singular.
  double TraceOfDampedInverse(const Eigen::Ref<const Matrix>& a, double a_scale,
                              double damping) {
    matrix_ = a_scale * a;
    matrix_.diagonal().array() += damping;
    const Eigen::Index n = matrix_.rows();
    const Matrix identity = Matrix::Identity(n, n);
    llt_.compute(matrix_);
    if (llt_.info() == Eigen::Success) return Matrix(llt_.solve(identity)).trace();
    ldlt_.compute(matrix_);
    if (ldlt_.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
    return Matrix(ldlt_.solve(identity)).trace();
  }

 private:
  Matrix matrix_;
  Eigen::LLT<Matrix> llt_;
  Eigen::LDLT<Matrix> ldlt_;
};

}  // namespace propsense::train::internal
