#include "propsense/train/gradient_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "propsense/train/error.h"

namespace propsense::train {
namespace {

double Step(double relative_step, double x) { return relative_step * std::max(1.0, std::abs(x)); }

void Validate(const GradientCheckOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("gradient check options: " + error);
}

}  // namespace

bool GradientCheckOptions::IsValid(std::string* error) const {
  if (!(relative_step > 0.0 && relative_step < 1.0)) {
    if (error != nullptr) *error = "relative_step must be in (0, 1), got " + std::to_string(relative_step);
    return false;
  }
  if (!(tolerance > 0.0)) {
    if (error != nullptr) *error = "tolerance must be > 0, got " + std::to_string(tolerance);
    return false;
  }
  return true;
}

std::string GradientCheckResult::ToString() const {
  std::ostringstream out;
  out << (passed ? "passed" : "FAILED") << ": max error " << max_error;
  if (worst_index >= 0) {
    out << " at parameter " << worst_index << " (analytic " << analytic(worst_index)
        << ", central difference " << numeric(worst_index) << ")";
  }
  return out.str();
}

std::string NormalEquationsCheckResult::ToString() const {
  std::ostringstream out;
  out << (passed ? "passed" : "FAILED") << ": J^T J error " << jt_j_error << ", J^T r error "
      << jt_r_error << ", r^T r error " << rtr_error;
  return out.str();
}

bool NumericGradient(DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                     double relative_step, Vector* gradient) {
  const Eigen::Index n = x.size();
  gradient->resize(n);
  Vector probe = x;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = Step(relative_step, x(i));
    double plus = 0.0;
    double minus = 0.0;
    probe(i) = x(i) + h;
    if (!f.Evaluate(probe, &plus, nullptr)) return false;
    probe(i) = x(i) - h;
    if (!f.Evaluate(probe, &minus, nullptr)) return false;
    probe(i) = x(i);
    (*gradient)(i) = (plus - minus) / (2.0 * h);  // central difference, O(h^2)
  }
  return true;
}

GradientCheckResult CheckGradient(DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                                  const GradientCheckOptions& options) {
  Validate(options);
  GradientCheckResult result;
  double cost = 0.0;
  if (!f.Evaluate(x, &cost, &result.analytic)) return result;
  if (!NumericGradient(f, x, options.relative_step, &result.numeric)) return result;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double error = std::abs(result.analytic(i) - result.numeric(i)) /
                         std::max(1.0, std::abs(result.numeric(i)));
    if (error > result.max_error || result.worst_index < 0) {
      result.max_error = error;
      result.worst_index = i;
    }
  }
  result.passed = result.max_error <= options.tolerance;
  return result;
}

Matrix NumericJacobian(const ResidualFunction& residuals, const Eigen::Ref<const Vector>& x,
                       double relative_step) {
  Vector probe = x;
  Vector plus;
  Vector minus;
  residuals(x, &plus);
  Matrix jacobian(plus.size(), x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = Step(relative_step, x(i));
    probe(i) = x(i) + h;
    residuals(probe, &plus);
    probe(i) = x(i) - h;
    residuals(probe, &minus);
    probe(i) = x(i);
    jacobian.col(i) = (plus - minus) / (2.0 * h);
  }
  return jacobian;
}

NormalEquationsCheckResult CheckNormalEquations(LeastSquaresFunction& f,
                                                const ResidualFunction& residuals,
                                                const Eigen::Ref<const Vector>& x,
                                                const GradientCheckOptions& options) {
  Validate(options);
  NormalEquationsCheckResult result;
  double rtr = 0.0;
  if (!f.EvaluateNormalEquations(x, &rtr, &result.analytic_jt_r, &result.analytic_jt_j)) {
    return result;
  }
  const Matrix jacobian = NumericJacobian(residuals, x, options.relative_step);
  Vector r;
  residuals(x, &r);
  result.numeric_jt_j = jacobian.transpose() * jacobian;
  result.numeric_jt_r = jacobian.transpose() * r;
  const double numeric_rtr = r.squaredNorm();
  result.jt_j_error = (result.analytic_jt_j - result.numeric_jt_j).cwiseAbs().maxCoeff() /
                      std::max(1.0, result.numeric_jt_j.cwiseAbs().maxCoeff());
  result.jt_r_error = (result.analytic_jt_r - result.numeric_jt_r).cwiseAbs().maxCoeff() /
                      std::max(1.0, result.numeric_jt_r.cwiseAbs().maxCoeff());
  result.rtr_error = std::abs(rtr - numeric_rtr) / std::max(1.0, numeric_rtr);
  result.passed = result.jt_j_error <= options.tolerance &&
                  result.jt_r_error <= options.tolerance && result.rtr_error <= options.tolerance;
  return result;
}

}  // namespace propsense::train
