// trainoss (Battiti 1992).
#include "propsense/train/one_step_secant.h"

#include <gtest/gtest.h>

#include "train/test_functions.h"

namespace propsense::train {
namespace {

TEST(OneStepSecant, ReachesTheQuadraticRosenbrockAndWoodMinima) {
  StoppingCriteria stopping;
  stopping.max_epochs = 5000;
  {
    testing::Quadratic f;
    Vector x = Vector::Zero(10);
    const TrainingSummary summary = MinimizeOneStepSecant(
        f, LineSearchType::kBacktracking, LineSearchOptions{}, stopping, &x);
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    EXPECT_LT((x - f.minimiser()).norm(), 1e-5) << summary.BriefReport();
  }
  {
    testing::Rosenbrock f;
    Vector x{{-1.2, 1.0}};
    const TrainingSummary summary = MinimizeOneStepSecant(
        f, LineSearchType::kBacktracking, LineSearchOptions{}, stopping, &x);
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    // srchbac's absolute minstep = 1e-6 ends the run once steps get that short.
    EXPECT_LT((x - Vector::Ones(2)).norm(), 1e-4) << summary.BriefReport();
  }
  {
    testing::Wood f;
    Vector x{{-3.0, -1.0, -3.0, -1.0}};
    const TrainingSummary summary = MinimizeOneStepSecant(
        f, LineSearchType::kBacktracking, LineSearchOptions{}, stopping, &x);
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    EXPECT_LT((x - Vector::Ones(4)).norm(), 1e-4) << summary.BriefReport();
  }
}

TEST(OneStepSecant, SecondDirectionIsTheMemorylessBfgsDirection) {
  // After one epoch, d = -H g with H the BFGS update of I by (s, y) (Battiti 1992 eq. 16).
  testing::Quadratic f;
  const Vector x0 = Vector::Zero(10);
  Vector x1 = x0;
  StoppingCriteria stopping;
  stopping.max_epochs = 1;
  MinimizeOneStepSecant(f, LineSearchType::kBacktracking, LineSearchOptions{}, stopping, &x1);
  double cost = 0.0;
  Vector g0(10), g1(10);
  f.Evaluate(x0, &cost, &g0);
  f.Evaluate(x1, &cost, &g1);
  const Vector s = x1 - x0, y = g1 - g0;
  const double sy = s.dot(y);
  const Matrix identity = Matrix::Identity(10, 10);
  const Matrix h = (identity - s * y.transpose() / sy) * (identity - y * s.transpose() / sy) +
                   s * s.transpose() / sy;
  const Vector d = -h * g1;
  // Run two epochs with golden-section search; the second move must be along d.
  Vector x2 = x0;
  stopping.max_epochs = 2;
  MinimizeOneStepSecant(f, LineSearchType::kBacktracking, LineSearchOptions{}, stopping, &x2);
  const Vector moved = x2 - x1;
  EXPECT_NEAR(moved.normalized().dot(d.normalized()), 1.0, 1e-10);
}

}  // namespace
}  // namespace propsense::train
