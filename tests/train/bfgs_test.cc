// trainbfg.
#include "propsense/train/bfgs.h"

#include <gtest/gtest.h>

#include "train/test_functions.h"

namespace propsense::train {
namespace {

TEST(Bfgs, ReachesTheQuadraticRosenbrockAndWoodMinima) {
  StoppingCriteria stopping;
  stopping.max_epochs = 1000;
  {
    testing::Quadratic f;
    Vector x = Vector::Zero(10);
    const TrainingSummary summary =
        MinimizeBfgs(f, LineSearchType::kBacktracking, LineSearchOptions{}, stopping, &x);
    EXPECT_TRUE(summary.stop_reason == StopReason::kMinGradient ||
                summary.stop_reason == StopReason::kGoal)  // cost 0 exactly is possible
        << summary.BriefReport();
    EXPECT_LT((x - f.minimiser()).norm(), 1e-6);
    EXPECT_LE(summary.epochs, 30);  // quasi-Newton: superlinear on a quadratic
  }
  {
    testing::Rosenbrock f;
    Vector x{{-1.2, 1.0}};
    const TrainingSummary summary =
        MinimizeBfgs(f, LineSearchType::kBacktracking, LineSearchOptions{}, stopping, &x);
    EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient) << summary.BriefReport();
    EXPECT_LT((x - Vector::Ones(2)).norm(), 1e-5);
  }
  {
    testing::Wood f;
    Vector x{{-3.0, -1.0, -3.0, -1.0}};
    const TrainingSummary summary =
        MinimizeBfgs(f, LineSearchType::kBacktracking, LineSearchOptions{}, stopping, &x);
    // MATLAB R2012b trainbfg: srchbac finds no lower cost near the minimum (a = 0), the restart
    // from H = I finds none either, and the run ends there (kMinStep) with |g| just above
    // min_grad.
    EXPECT_TRUE(summary.stop_reason == StopReason::kMinGradient ||
                summary.stop_reason == StopReason::kMinStep)
        << summary.BriefReport();
    EXPECT_LT(summary.final_cost, 1e-12) << summary.BriefReport();
    EXPECT_LT((x - Vector::Ones(4)).norm(), 1e-5);
  }
}

TEST(Bfgs, WorksWithTheOtherLineSearches) {
  for (LineSearchType search : {LineSearchType::kCharalambous, LineSearchType::kGoldenSection,
                                LineSearchType::kBrent}) {
    testing::Rosenbrock f;
    Vector x{{-1.2, 1.0}};
    StoppingCriteria stopping;
    stopping.max_epochs = 2000;
    const TrainingSummary summary = MinimizeBfgs(f, search, LineSearchOptions{}, stopping, &x);
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    EXPECT_LT((x - Vector::Ones(2)).norm(), 1e-3) << ToString(search) << summary.BriefReport();
  }
}

}  // namespace
}  // namespace propsense::train
