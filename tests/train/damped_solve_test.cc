// The damped Levenberg–Marquardt solve (internal/damped_solve.h): Eigen's LLT and LAPACK's
// dpotrf/dpotrs against the eigendecomposition of the same matrix (independent truth: the
// solution Q diag(1 / (lambda + d)) Q^T (-b) and the trace sum 1 / (lambda + d)), Cholesky's
// backward-error bound, the LDL^T fallback on indefinite systems, and which factorisation small
// and large systems get.
#include "internal/damped_solve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>

namespace propsense::train::internal {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// A symmetric matrix Q diag(lambda) Q^T with the given eigenvalues, Q a seeded random orthogonal
// matrix (Householder QR of a Gaussian matrix).
Matrix WithEigenvalues(const Vector& lambda, std::uint64_t seed) {
  const Eigen::Index n = lambda.size();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Matrix g(n, n);
  for (Eigen::Index c = 0; c < n; ++c) {
    for (Eigen::Index r = 0; r < n; ++r) g(r, c) = normal(rng);
  }
  const Matrix q = Eigen::HouseholderQR<Matrix>(g).householderQ();
  Matrix a = q * lambda.asDiagonal() * q.transpose();
  // Exactly symmetric, as J^T J is (the objective mirrors its lower triangle).
  return Matrix(a.selfadjointView<Eigen::Lower>());
}

Vector RandomVector(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Vector v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = normal(rng);
  return v;
}

// A J^T J-like Gram matrix J^T J of a seeded 2n x n Gaussian J (positive definite, condition
// about 30), not scaled.
Matrix RandomGram(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Matrix j(2 * n, n);
  for (Eigen::Index c = 0; c < n; ++c) {
    for (Eigen::Index r = 0; r < 2 * n; ++r) j(r, c) = normal(rng);
  }
  Matrix a = j.transpose() * j;
  return Matrix(a.selfadjointView<Eigen::Lower>());
}

// Higham, Accuracy and Stability of Numerical Algorithms (2002), Thm 10.4: the computed Cholesky
// solution satisfies (M + dM) x = -b with |dM| <= gamma_{3n+1} |R^T| |R|, gamma_k = k u / (1 - k u).
// In norms || |R^T| |R| ||_2 <= n ||M||_2 (||R||_2^2 = ||M||_2 and || |R| ||_2 <= sqrt(n) ||R||_2), but for these
// well-scaled Gram matrices it is about ||M||_2, so the bound used is gamma_{3n+1} ||M|| ||x||
// (the method achieves about sqrt(n) u: the bound is a hundred times that at n = 400).
double CholeskyResidualBound(Eigen::Index n) {
  const double k = static_cast<double>(3 * n + 1);
  return k * kEps / (1.0 - k * kEps);
}

// The damped system M = s A + d I through the eigendecomposition: -M^{-1} b and tr(M^{-1}).
struct Reference {
  Vector step;
  double trace = 0.0;
  double condition = 0.0;
};
Reference ByEigendecomposition(const Matrix& a, double s, double d, const Vector& b) {
  Matrix m = s * a;
  m.diagonal().array() += d;
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(m);
  const Vector& lambda = eigen.eigenvalues();
  const Matrix& q = eigen.eigenvectors();
  Reference r;
  r.step = -(q * (q.transpose() * b).cwiseQuotient(lambda));
  r.trace = lambda.cwiseInverse().sum();
  r.condition = lambda.cwiseAbs().maxCoeff() / lambda.cwiseAbs().minCoeff();
  return r;
}

double RelativeResidual(const Matrix& a, double s, double d, const Vector& b, const Vector& x) {
  Matrix m = s * a;
  m.diagonal().array() += d;
  return (m * x + b).norm() / (m.norm() * x.norm());
}

TEST(DampedSolver, ChoosesLapackOnlyForLargeSystemsInABuildWithIt) {
  EXPECT_EQ(ChooseDampedFactorisation(41, true), DampedFactorisation::kEigenLlt);  // 2-10-1
  EXPECT_EQ(ChooseDampedFactorisation(kLapackMinUnknowns - 1, true),
            DampedFactorisation::kEigenLlt);
  EXPECT_EQ(ChooseDampedFactorisation(901, false), DampedFactorisation::kEigenLlt);
  EXPECT_EQ(ChooseDampedFactorisation(901, true), DampedSolverHasLapack()
                                                      ? DampedFactorisation::kLapackPotrf
                                                      : DampedFactorisation::kEigenLlt);
  EXPECT_EQ(DampedSolver(901, DampedFactorisation::kLapackPotrf).factorisation(),
            DampedSolverHasLapack() ? DampedFactorisation::kLapackPotrf
                                    : DampedFactorisation::kEigenLlt);
}

// Below kLapackMinUnknowns the solver is Eigen's LLT of s A + d I exactly, in every build.
TEST(DampedSolver, SmallSystemsGiveEigenLltBitForBit) {
  const Eigen::Index n = 41;
  const Matrix a = RandomGram(n, 3);
  const Vector b = RandomVector(n, 4);
  const double s = 1.0 / 82.0, d = 1e-3;
  DampedSolver solver(n);
  Vector step(n);
  ASSERT_TRUE(solver.Solve(a, s, d, b, &step));
  Matrix m = s * a;
  m.diagonal().array() += d;
  const Vector expected = -Eigen::LLT<Matrix>(m).solve(b);
  for (Eigen::Index i = 0; i < n; ++i) EXPECT_EQ(step(i), expected(i)) << i;
  const Matrix identity = Matrix::Identity(n, n);
  EXPECT_EQ(solver.TraceOfDampedInverse(a, s, d),
            Matrix(Eigen::LLT<Matrix>(m).solve(identity)).trace());
}

// Both factorisations on SPD systems of kLapackMinUnknowns and 400 unknowns: the residual within
// Cholesky's backward-error bound, the step and the trace within condition x that bound of the
// eigendecomposition's, and so within twice that of each other.
TEST(DampedSolver, LapackAndEigenAgreeWithTheEigendecompositionOnASpdSystem) {
  for (const Eigen::Index n : {Eigen::Index{kLapackMinUnknowns}, Eigen::Index{400}}) {
    SCOPED_TRACE(n);
    const Matrix a = RandomGram(n, 11);
    const Vector b = RandomVector(n, 12);
    const double s = 1.0 / static_cast<double>(2 * n), d = 1e-2;
    const Reference reference = ByEigendecomposition(a, s, d, b);
    const double bound = CholeskyResidualBound(n);
    // The reference is itself backward stable (the symmetric QR algorithm, error about n u):
    // forward errors of both are bounded by condition x bound.
    const double forward = reference.condition * bound;
    Vector steps[2];
    double traces[2] = {};
    int k = 0;
    for (const DampedFactorisation f :
         {DampedFactorisation::kEigenLlt, DampedFactorisation::kLapackPotrf}) {
      DampedSolver solver(n, f);
      Vector& step = steps[k];
      step.resize(n);
      ASSERT_TRUE(solver.Solve(a, s, d, b, &step));
      EXPECT_FALSE(solver.last_used_ldlt());
      EXPECT_LE(RelativeResidual(a, s, d, b, step), bound);
      EXPECT_LE((step - reference.step).norm() / reference.step.norm(), forward);
      traces[k] = solver.TraceOfDampedInverse(a, s, d);
      EXPECT_FALSE(solver.last_used_ldlt());
      EXPECT_NEAR(traces[k], reference.trace, forward * reference.trace);
      ++k;
    }
    EXPECT_LE((steps[1] - steps[0]).norm() / steps[0].norm(), 2.0 * forward);
    EXPECT_NEAR(traces[1], traces[0], 2.0 * forward * traces[0]);
    // The trace through LAPACK is ||L^{-1}||_F^2, not an inverse: check it against the explicit
    // inverse too (Eigen's LU, a third method).
    Matrix m = s * a;
    m.diagonal().array() += d;
    EXPECT_NEAR(traces[1], m.inverse().trace(), 2.0 * forward * traces[0]);
  }
}

// A symmetric indefinite system (eigenvalues of both signs, none small): Cholesky fails, LDL^T
// with pivoting solves it; the step and the trace are the eigendecomposition's.
TEST(DampedSolver, FallsBackToLdltWhenTheDampedMatrixIsNotPositiveDefinite) {
  for (const Eigen::Index n : {Eigen::Index{30}, Eigen::Index{200}}) {
    SCOPED_TRACE(n);
    Vector lambda(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double magnitude = 1.0 + 3.0 * static_cast<double>(i) / static_cast<double>(n);
      lambda(i) = i % 3 == 0 ? -magnitude : magnitude;
    }
    const Matrix a = WithEigenvalues(lambda, 21);
    const Vector b = RandomVector(n, 22);
    const double s = 0.5, d = 0.25;  // eigenvalues of s A + d I in [-1.75, -0.25] U [0.75, 2.25]
    const Reference reference = ByEigendecomposition(a, s, d, b);
    // LDL^T with Bunch–Kaufman-like diagonal pivoting: backward error of the same order as
    // Cholesky's for these well-conditioned systems (growth bounded by the pivoting); a factor
    // 10 for the growth.
    const double forward = 10.0 * reference.condition * CholeskyResidualBound(n);
    for (const DampedFactorisation f :
         {DampedFactorisation::kEigenLlt, DampedFactorisation::kLapackPotrf}) {
      DampedSolver solver(n, f);
      Vector step(n);
      ASSERT_TRUE(solver.Solve(a, s, d, b, &step));
      EXPECT_TRUE(solver.last_used_ldlt());
      EXPECT_LE((step - reference.step).norm() / reference.step.norm(), forward);
      EXPECT_NEAR(solver.TraceOfDampedInverse(a, s, d), reference.trace,
                  forward * std::abs(reference.trace) + forward);
      EXPECT_TRUE(solver.last_used_ldlt());
      // The same solver afterwards on a positive-definite system: Cholesky again, not LDL^T.
      const Matrix spd = RandomGram(n, 23);
      ASSERT_TRUE(solver.Solve(spd, 1.0, 1.0, b, &step));
      EXPECT_FALSE(solver.last_used_ldlt());
      EXPECT_LE(RelativeResidual(spd, 1.0, 1.0, b, step), CholeskyResidualBound(n));
    }
  }
}

// The LAPACK path reads only the lower triangle of a (the upper one here is garbage): the step
// is that of the symmetric matrix.
TEST(DampedSolver, LapackReadsOnlyTheLowerTriangle) {
  if (!DampedSolverHasLapack()) GTEST_SKIP() << "built without LAPACK (PROPSENSE_BLAS off)";
  const Eigen::Index n = 120;
  const Matrix a = RandomGram(n, 31);
  Matrix garbage = a;
  garbage.triangularView<Eigen::StrictlyUpper>().setConstant(
      std::numeric_limits<double>::quiet_NaN());
  const Vector b = RandomVector(n, 32);
  DampedSolver solver(n, DampedFactorisation::kLapackPotrf);
  Vector from_full(n), from_lower(n);
  ASSERT_TRUE(solver.Solve(a, 0.01, 0.1, b, &from_full));
  ASSERT_TRUE(solver.Solve(garbage, 0.01, 0.1, b, &from_lower));
  for (Eigen::Index i = 0; i < n; ++i) EXPECT_EQ(from_full(i), from_lower(i)) << i;
  EXPECT_EQ(solver.TraceOfDampedInverse(a, 0.01, 0.1),
            solver.TraceOfDampedInverse(garbage, 0.01, 0.1));
}

}  // namespace
}  // namespace propsense::train::internal
