#pragma once
// Test functions with known minima for the trainer tests (Moré, Garbow & Hillstrom 1981,
// "Testing unconstrained optimization software", ACM TOMS 7:17-41, problems 1 and 14), a convex
// quadratic and a seeded nonlinear regression. The least-squares forms follow the contract
// cost = (1/m) sum r_i^2, gradient = (2/m) J^T r.
#include <cmath>
#include <random>

#include <Eigen/Cholesky>

#include "propsense/train/objective.h"

namespace propsense::train::testing {

// Residuals r(x) and Jacobian J(x) of a least-squares problem; the base class supplies the
// cost, gradient and normal equations from them.
class ResidualFunction : public LeastSquaresFunction {
 public:
  ResidualFunction(Eigen::Index n, Eigen::Index m) : n_(n), m_(m), r_(m), j_(m, n) {}
  Eigen::Index num_parameters() const override { return n_; }
  Eigen::Index num_residuals() const override { return m_; }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    Residuals(x, &r_, gradient ? &j_ : nullptr);
    *cost = r_.squaredNorm() / static_cast<double>(m_);
    if (gradient) *gradient = (2.0 / static_cast<double>(m_)) * j_.transpose() * r_;
    ++num_evaluations;
    return std::isfinite(*cost);
  }
  bool EvaluateNormalEquations(const Eigen::Ref<const Vector>& x, double* sum_squared,
                               Vector* jt_r, Matrix* jt_j) override {
    Residuals(x, &r_, &j_);
    *sum_squared = r_.squaredNorm();
    *jt_r = j_.transpose() * r_;
    *jt_j = j_.transpose() * j_;
    ++num_evaluations;
    return std::isfinite(*sum_squared);
  }
  virtual void Residuals(const Eigen::Ref<const Vector>& x, Vector* r, Matrix* j) const = 0;
  int num_evaluations = 0;

 private:
  Eigen::Index n_, m_;
  Vector r_;
  Matrix j_;
};

// Rosenbrock, MGH problem 1: r1 = 10 (x2 - x1^2), r2 = 1 - x1; minimum 0 at (1, 1); standard
// start (-1.2, 1).
class RosenbrockResiduals : public ResidualFunction {
 public:
  RosenbrockResiduals() : ResidualFunction(2, 2) {}
  void Residuals(const Eigen::Ref<const Vector>& x, Vector* r, Matrix* j) const override {
    (*r)[0] = 10.0 * (x[1] - x[0] * x[0]);
    (*r)[1] = 1.0 - x[0];
    if (j) *j << -20.0 * x[0], 10.0, -1.0, 0.0;
  }
  static Vector Start() { return Vector{{-1.2, 1.0}}; }
};

// Wood, MGH problem 14: r1 = 10 (x2 - x1^2), r2 = 1 - x1, r3 = sqrt(90) (x4 - x3^2),
// r4 = 1 - x3, r5 = sqrt(10) (x2 + x4 - 2), r6 = (x2 - x4) / sqrt(10); minimum 0 at (1,1,1,1);
// standard start (-3, -1, -3, -1).
class WoodResiduals : public ResidualFunction {
 public:
  WoodResiduals() : ResidualFunction(4, 6) {}
  void Residuals(const Eigen::Ref<const Vector>& x, Vector* r, Matrix* j) const override {
    const double s90 = std::sqrt(90.0), s10 = std::sqrt(10.0);
    *r << 10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0], s90 * (x[3] - x[2] * x[2]), 1.0 - x[2],
        s10 * (x[1] + x[3] - 2.0), (x[1] - x[3]) / s10;
    if (j) {
      j->setZero();
      (*j)(0, 0) = -20.0 * x[0], (*j)(0, 1) = 10.0;
      (*j)(1, 0) = -1.0;
      (*j)(2, 2) = -2.0 * s90 * x[2], (*j)(2, 3) = s90;
      (*j)(3, 2) = -1.0;
      (*j)(4, 1) = s10, (*j)(4, 3) = s10;
      (*j)(5, 1) = 1.0 / s10, (*j)(5, 3) = -1.0 / s10;
    }
  }
  static Vector Start() { return Vector{{-3.0, -1.0, -3.0, -1.0}}; }
};

// Rosenbrock in its usual scalar form f = 100 (x2 - x1^2)^2 + (1 - x1)^2.
class Rosenbrock : public DifferentiableFunction {
 public:
  Eigen::Index num_parameters() const override { return 2; }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    const double a = x[1] - x[0] * x[0], b = 1.0 - x[0];
    *cost = 100.0 * a * a + b * b;
    if (gradient) {
      gradient->resize(2);
      (*gradient)[0] = -400.0 * a * x[0] - 2.0 * b;
      (*gradient)[1] = 200.0 * a;
    }
    ++num_evaluations;
    return std::isfinite(*cost);
  }
  int num_evaluations = 0;
};

// Wood in its scalar form (MGH 14): f = 100(x2-x1^2)^2 + (1-x1)^2 + 90(x4-x3^2)^2 + (1-x3)^2
// + 10.1((x2-1)^2 + (x4-1)^2) + 19.8(x2-1)(x4-1).
class Wood : public DifferentiableFunction {
 public:
  Eigen::Index num_parameters() const override { return 4; }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    const double a = x[1] - x[0] * x[0], b = 1.0 - x[0], c = x[3] - x[2] * x[2], d = 1.0 - x[2];
    const double e = x[1] - 1.0, g = x[3] - 1.0;
    *cost = 100.0 * a * a + b * b + 90.0 * c * c + d * d + 10.1 * (e * e + g * g) + 19.8 * e * g;
    if (gradient) {
      gradient->resize(4);
      (*gradient)[0] = -400.0 * a * x[0] - 2.0 * b;
      (*gradient)[1] = 200.0 * a + 20.2 * e + 19.8 * g;
      (*gradient)[2] = -360.0 * c * x[2] - 2.0 * d;
      (*gradient)[3] = 180.0 * c + 20.2 * g + 19.8 * e;
    }
    ++num_evaluations;
    return std::isfinite(*cost);
  }
  int num_evaluations = 0;
};

// Convex quadratic f = 1/2 (x - x*)^T A (x - x*) on n = 10, A = I + B B^T / n with a fixed
// B_ij = sin(i + 2 j + 1): eigenvalues in [1, ~4], minimiser x*_i = (i + 1) / 10.
inline Matrix QuadraticMatrix(Eigen::Index n) {
  Matrix b(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) b(i, j) = std::sin(static_cast<double>(i + 2 * j + 1));
  return Matrix::Identity(n, n) + b * b.transpose() / static_cast<double>(n);
}

class Quadratic : public DifferentiableFunction {
 public:
  explicit Quadratic(Eigen::Index n = 10) : a_(QuadraticMatrix(n)), minimiser_(n), work_(n) {
    for (Eigen::Index i = 0; i < n; ++i) minimiser_[i] = static_cast<double>(i + 1) / 10.0;
  }
  Eigen::Index num_parameters() const override { return a_.rows(); }
  bool Evaluate(const Eigen::Ref<const Vector>& x, double* cost, Vector* gradient) override {
    work_ = x - minimiser_;
    *cost = 0.5 * work_.dot(a_ * work_);
    if (gradient) *gradient = a_ * work_;
    return true;
  }
  const Vector& minimiser() const { return minimiser_; }
  const Matrix& matrix() const { return a_; }

 private:
  Matrix a_;
  Vector minimiser_;
  Vector work_;
};

// Least-squares form of the quadratic: r = L^T (x - x*) with A = L L^T (Cholesky), m = n, so
// cost = (x - x*)^T A (x - x*) / n.
class QuadraticResiduals : public ResidualFunction {
 public:
  explicit QuadraticResiduals(Eigen::Index n = 10)
      : ResidualFunction(n, n), factor_(Matrix(QuadraticMatrix(n).llt().matrixL()).transpose()),
        minimiser_(n) {
    for (Eigen::Index i = 0; i < n; ++i) minimiser_[i] = static_cast<double>(i + 1) / 10.0;
  }
  void Residuals(const Eigen::Ref<const Vector>& x, Vector* r, Matrix* j) const override {
    *r = factor_ * (x - minimiser_);
    if (j) *j = factor_;
  }
  const Vector& minimiser() const { return minimiser_; }

 private:
  Matrix factor_;
  Vector minimiser_;
};

// y = a exp(b t) + c on 50 points t in [0, 2], a = 2, b = -1.5, c = 0.5, Gaussian noise
// sigma = 0.01 from std::mt19937_64 seeded 20261214. Residuals r_i = model(t_i) - y_i.
class ExponentialRegression : public ResidualFunction {
 public:
  static constexpr double kA = 2.0, kB = -1.5, kC = 0.5, kNoise = 0.01;
  ExponentialRegression() : ResidualFunction(3, 50), t_(50), y_(50) {
    std::mt19937_64 rng(20261214);
    std::normal_distribution<double> noise(0.0, kNoise);
    for (int i = 0; i < 50; ++i) {
      t_[i] = 2.0 * i / 49.0;
      y_[i] = kA * std::exp(kB * t_[i]) + kC + noise(rng);
    }
  }
  void Residuals(const Eigen::Ref<const Vector>& x, Vector* r, Matrix* j) const override {
    for (int i = 0; i < 50; ++i) {
      const double e = std::exp(x[1] * t_[i]);
      (*r)[i] = x[0] * e + x[2] - y_[i];
      if (j) {
        (*j)(i, 0) = e;
        (*j)(i, 1) = x[0] * t_[i] * e;
        (*j)(i, 2) = 1.0;
      }
    }
  }
  static Vector Start() { return Vector{{1.0, -0.5, 0.0}}; }

 private:
  Vector t_, y_;
};

}  // namespace propsense::train::testing
