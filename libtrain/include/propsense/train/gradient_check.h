#pragma once
// Central-difference checks of analytic gradients and of Gauss–Newton normal equations, for
// tests of any DifferentiableFunction / LeastSquaresFunction.
#include <functional>
#include <string>

#include <Eigen/Core>

#include "propsense/train/objective.h"

namespace propsense::train {

struct GradientCheckOptions {
  // Step h_i = relative_step * max(1, |x_i|) for the central difference (f(x+h)-f(x-h))/(2h).
  double relative_step = 1e-6;
  // A component passes when |analytic - numeric| <= tolerance * max(1, |numeric|).
  double tolerance = 1e-6;
  bool IsValid(std::string* error) const;
};

struct GradientCheckResult {
  bool passed = false;
  double max_error = 0.0;        // max_i |a_i - n_i| / max(1, |n_i|)
  Eigen::Index worst_index = -1;  // where max_error occurs
  Vector analytic;
  Vector numeric;
  std::string ToString() const;
};

// Central-difference gradient of f at x (2 n cost evaluations). Returns false if f fails.
bool NumericGradient(DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                     double relative_step, Vector* gradient);
// Compares f's analytic gradient with central differences. Throws InputError on bad options.
GradientCheckResult CheckGradient(DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                                  const GradientCheckOptions& options = {});

// residuals(x, &r) evaluates a residual vector.
using ResidualFunction = std::function<void(const Eigen::Ref<const Vector>& x, Vector* residuals)>;
// Central-difference Jacobian (rows = residuals, cols = parameters).
Matrix NumericJacobian(const ResidualFunction& residuals, const Eigen::Ref<const Vector>& x,
                       double relative_step);

struct NormalEquationsCheckResult {
  bool passed = false;
  double jt_j_error = 0.0;   // max |analytic - numeric| / max(1, max |numeric J^T J|)
  double jt_r_error = 0.0;   // likewise for J^T r
  double rtr_error = 0.0;    // |analytic - r^T r| / max(1, r^T r)
  Matrix analytic_jt_j, numeric_jt_j;
  Vector analytic_jt_r, numeric_jt_r;
  std::string ToString() const;
};
// Compares f.EvaluateNormalEquations with J^T J, J^T r and r^T r built from a central-difference
// Jacobian of `residuals` (which must be the residuals that f's normal equations describe).
NormalEquationsCheckResult CheckNormalEquations(LeastSquaresFunction& f,
                                                const ResidualFunction& residuals,
                                                const Eigen::Ref<const Vector>& x,
                                                const GradientCheckOptions& options = {});

}  // namespace propsense::train
