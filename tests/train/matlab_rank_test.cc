// trainbfg's rank test: the Cholesky certificate of MatlabFullRank gives MatlabRank's answer on
// symmetric matrices of known eigenvalues — well conditioned (the certificate decides), with an
// eigenvalue just below and just above MATLAB's tolerance, and indefinite (the eigensolver
// decides).
#include "internal/matlab_rank.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/QR>

namespace propsense::train::internal {
namespace {

// Q diag(eigenvalues) Q^T with a random orthogonal Q, symmetrised exactly.
Matrix WithEigenvalues(const Vector& eigenvalues, unsigned seed) {
  const Eigen::Index n = eigenvalues.size();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Matrix a(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) a(i, j) = normal(rng);
  }
  const Matrix q = Eigen::HouseholderQR<Matrix>(a).householderQ();
  Matrix h = q * eigenvalues.asDiagonal() * q.transpose();
  const Matrix symmetric = 0.5 * (h + h.transpose());
  return symmetric;
}

// MATLAB's tolerance n eps(sigma_max) for a largest singular value of about 1.
double Tolerance(Eigen::Index n) {
  return static_cast<double>(n) * std::numeric_limits<double>::epsilon();
}

TEST(MatlabRank, TheCertificateAgreesWithTheEigensolver) {
  for (const Eigen::Index n : {Eigen::Index{5}, Eigen::Index{40}, Eigen::Index{200}}) {
    Vector well = Vector::LinSpaced(n, 1e-3, 1.0);
    Matrix h = WithEigenvalues(well, 1);
    EXPECT_TRUE(MatlabFullRank(h)) << n;
    EXPECT_EQ(MatlabRank(h), n);

    Vector below = well;
    below[0] = 1e-3 * Tolerance(n);  // far below the tolerance: rank n - 1
    h = WithEigenvalues(below, 2);
    EXPECT_EQ(MatlabRank(h), n - 1) << n;
    EXPECT_FALSE(MatlabFullRank(h)) << n;

    Vector above = well;
    above[0] = 1e3 * Tolerance(n);  // above the tolerance, below the certificate's shift
    h = WithEigenvalues(above, 3);
    EXPECT_EQ(MatlabRank(h), n) << n;
    EXPECT_TRUE(MatlabFullRank(h)) << n;

    Vector indefinite = well;
    indefinite.head(n / 2) *= -1.0;  // full rank, not positive definite
    h = WithEigenvalues(indefinite, 4);
    EXPECT_EQ(MatlabRank(h), n) << n;
    EXPECT_TRUE(MatlabFullRank(h)) << n;
  }
  EXPECT_TRUE(MatlabFullRank(Matrix(0, 0)));
  EXPECT_FALSE(MatlabFullRank(Matrix::Zero(3, 3)));
  EXPECT_TRUE(MatlabFullRank(Matrix::Identity(4, 4)));
}

}  // namespace
}  // namespace propsense::train::internal
