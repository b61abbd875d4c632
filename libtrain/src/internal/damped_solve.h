#pragma once
// Solves the damped normal equations (A + d I) x = -b of Levenberg–Marquardt steps by Cholesky,
// falling back to LDL^T when the Cholesky factorisation fails. The workspace is sized once.
//
// Two factorisations: Eigen's LLT (every build; bit-identical to the solver before LAPACK was
// used), and LAPACK's dpotrf/dpotrs from the OpenBLAS libtrain is built with (PROPSENSE_BLAS),
// 2.5-3.5x faster at 901 unknowns on one core (by the machine's load), with other rounding. The
// LAPACK one is taken from kLapackMinUnknowns up (bench_lm --solve-sizes measures the
// crossover), so small networks keep Eigen's bits. Both fall back to Eigen's LDL^T.
#include <Eigen/Cholesky>

#include "propsense/train/objective.h"

namespace propsense::train::internal {

enum class DampedFactorisation { kEigenLlt, kLapackPotrf };

// Systems with fewer unknowns stay on Eigen's LLT. Measured (bench_lm --solve-sizes, one core of
// the AMD EPYC, OpenBLAS 0.3.21 "Zen" kernels against this build's SSE2 Eigen): dpotrf + dpotrs
// overtakes LLT at about 16-21 unknowns, is 1.4-1.5x faster at 41, 1.5-1.6x at 61, 2x at 121
// and 2.5-3.6x at 901 (the trace 2.4x at 41, 8-10x at 901). The threshold sits above the speed crossover so
// the 41-weight 2-10-1 nets (the study's size, the command's default on two inputs) and nets
// below 64 weights keep the bits of builds without LAPACK, where the solve is also a few
// microseconds.
inline constexpr Eigen::Index kLapackMinUnknowns = 64;

// Whether libtrain was built with a LAPACK (PROPSENSE_BLAS and OpenBLAS found).
bool DampedSolverHasLapack();

// The factorisation DampedSolver(n, use_lapack) uses: kLapackPotrf when use_lapack, built with
// LAPACK and n >= kLapackMinUnknowns; kEigenLlt otherwise.
DampedFactorisation ChooseDampedFactorisation(Eigen::Index n, bool use_lapack);

class DampedSolver {
 public:
  explicit DampedSolver(Eigen::Index n, bool use_lapack = true)
      : DampedSolver(n, ChooseDampedFactorisation(n, use_lapack)) {}
  // Exactly this factorisation (kLapackPotrf without LAPACK in the build: kEigenLlt).
  DampedSolver(Eigen::Index n, DampedFactorisation factorisation);

  // *step = -(a + damping I)^{-1} b, a scaled by a_scale. false when the system is singular or
  // the step is not finite. Reads the lower triangle of a only on the LAPACK path, all of it on
  // Eigen's (where the copy is what LLT factors).
  bool Solve(const Eigen::Ref<const Matrix>& a, double a_scale, double damping,
             const Eigen::Ref<const Vector>& b, Vector* step);

  // tr((a_scale a + damping I)^{-1}); NaN when singular.
  double TraceOfDampedInverse(const Eigen::Ref<const Matrix>& a, double a_scale, double damping);

  DampedFactorisation factorisation() const { return factorisation_; }
  // Whether the last Solve / TraceOfDampedInverse fell back to LDL^T (Cholesky failed: the
  // damped matrix is not numerically positive definite).
  bool last_used_ldlt() const { return last_used_ldlt_; }

 private:
  // matrix_'s lower triangle := a_scale a + damping I (the LAPACK path's copy: half of a).
  void CopyDampedLower(const Eigen::Ref<const Matrix>& a, double a_scale, double damping);

  DampedFactorisation factorisation_;
  Matrix matrix_;
  Eigen::LLT<Matrix> llt_;
  Eigen::LDLT<Matrix> ldlt_;
  bool last_used_ldlt_ = false;
};

}  // namespace propsense::train::internal
