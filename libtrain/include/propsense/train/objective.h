#pragma once
// What every trainer minimises: a function of one flat parameter vector. Trainers know nothing
// about networks; a network objective is one such function (ensmallen/mlpack style).
#include <Eigen/Core>

namespace propsense::train {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;  // column-major; samples are columns

class DifferentiableFunction {
 public:
  virtual ~DifferentiableFunction() = default;
  virtual Eigen::Index num_parameters() const = 0;
  // Cost at x and, when gradient != nullptr, its gradient d cost / d x (resized by the callee
  // only if its size differs). Returns false when cost or gradient is not finite.
  // Must not allocate once the function's workspace is sized (the network objective proves
  // this with EIGEN_RUNTIME_NO_MALLOC).
  virtual bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) = 0;
};

// A cost that is a mean of squared residuals, cost = (1/m) * sum_i r_i(x)^2 (+ optional
// regularisation folded in by the implementation), for Levenberg–Marquardt and Bayesian
// regularisation.
class LeastSquaresFunction : public DifferentiableFunction {
 public:
  // m, the number of residuals (outputs x samples for a network).
  virtual Eigen::Index num_residuals() const = 0;
  // Gauss–Newton normal equations with J = d r / d x, accumulated without forming the full J
  // for large m: jt_j = J^T J (n x n), jt_r = J^T r (n), both unscaled sums over residuals, so the
  // MATLAB trainlm step is dx = -(J^T J + mu I)^{-1} J^T r. sum_squared_residuals = r^T r.
  // Returns false when anything is not finite.
  virtual bool EvaluateNormalEquations(const Eigen::Ref<const Vector>& x,
                                       double* sum_squared_residuals, Vector* jt_r,
                                       Matrix* jt_j) = 0;
};

}  // namespace propsense::train
