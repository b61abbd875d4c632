#pragma once
// MATLAB's rank test of trainbfg's symmetric matrix H (rank(H) == n), with a cheap certificate
// in front of the eigensolver: a Cholesky factorisation of H - shift I costs about a sixth of a
// symmetric eigensolver (19 ms against 110 ms for the 901 weights of a 16-50-1 net).
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "propsense/train/objective.h"

namespace propsense::train::internal {

// rank(h) with MATLAB's default tolerance max(size(h)) eps(largest singular value). h is
// symmetric (symmetric rank-two updates of I), so its singular values are |eigenvalues|: a
// symmetric eigensolver, not Eigen's BDCSVD, whose template instances the linker would share with
// Ceres's own (compiled with other flags; under ASan that pairing freed memory it had not
// allocated).
inline Eigen::Index MatlabRank(const Matrix& h) {
  if (h.size() == 0) return 0;
  const Vector singular =
      Eigen::SelfAdjointEigenSolver<Matrix>(h, Eigen::EigenvaluesOnly).eigenvalues().cwiseAbs();
  const double largest = singular.maxCoeff();
  const double tolerance = static_cast<double>(std::max(h.rows(), h.cols())) *
                           (std::nextafter(largest, std::numeric_limits<double>::infinity()) -
                            largest);
  return (singular.array() > tolerance).count();
}

// MatlabRank(h) == h.rows() for a symmetric h. When the Cholesky factorisation of h - s I
// succeeds, h - s I + E is positive definite with ||E||_2 <= 4n(3n+1)u ||h - s I||_2 (Higham 2002,
// Accuracy and Stability of Numerical Algorithms, Thm 10.3), so every eigenvalue of h exceeds
// s - ||E||_2; s is chosen so that this is above MATLAB's tolerance n eps(sigma_max) <=
// n 2u ||h||_inf, with a factor 2 to spare (it covers the rounding of h - s I and the share of s
// in ||h - s I||). Otherwise (an ill-conditioned or indefinite h, condition above about
// 1 / (24 n^2 u)) the eigensolver decides, so the answer is always MatlabRank's.
inline bool MatlabFullRank(const Matrix& h) {
  const Eigen::Index n = h.rows();
  if (n == 0) return true;
  const double norm_bound = h.cwiseAbs().rowwise().sum().maxCoeff();  // >= ||h||_2
  if (std::isfinite(norm_bound) && norm_bound > 0.0) {
    constexpr double u = std::numeric_limits<double>::epsilon() / 2.0;
    const double nd = static_cast<double>(n);
    const double shift = 2.0 * (4.0 * nd * (3.0 * nd + 1.0) + 2.0 * nd) * u * norm_bound;
    Matrix shifted = h;
    shifted.diagonal().array() -= shift;
    const Eigen::LLT<Matrix> cholesky(shifted);
    if (cholesky.info() == Eigen::Success) return true;
  }
  return MatlabRank(h) == n;
}

}  // namespace propsense::train::internal
