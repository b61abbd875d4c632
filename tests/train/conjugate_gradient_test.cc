// traincgf / traincgp / traincgb with each line search.
#include "propsense/train/conjugate_gradient.h"

#include <gtest/gtest.h>

#include <cmath>

#include "train/test_functions.h"

namespace propsense::train {
namespace {

const ConjugateGradientUpdate kUpdates[] = {ConjugateGradientUpdate::kFletcherReeves,
                                            ConjugateGradientUpdate::kPolakRibiere,
                                            ConjugateGradientUpdate::kPowellBeale};
const LineSearchType kSearches[] = {LineSearchType::kCharalambous, LineSearchType::kBacktracking,
                                    LineSearchType::kGoldenSection, LineSearchType::kBrent};

TEST(ConjugateGradient, EveryUpdateWithEveryLineSearchMinimisesTheQuadratic) {
  for (ConjugateGradientUpdate update : kUpdates) {
    for (LineSearchType search : kSearches) {
      testing::Quadratic f;
      Vector x = Vector::Zero(10);
      StoppingCriteria stopping;
      stopping.max_epochs = 2000;
      stopping.min_gradient = 1e-8;
      // MATLAB's searches stop when their interval is shorter than tol = max(a, delta) /
      // scale_tol along the unit direction (delta = 0.01, scale_tol = 20 by default), which
      // ends srchgol's runs with a zero step about 1e-4 from x*; a finer search reaches 1e-5.
      LineSearchOptions fine;
      fine.delta = 1e-6;
      fine.scale_tolerance = 1000;
      const TrainingSummary summary =
          MinimizeConjugateGradient(f, update, search, fine, stopping, &x);
      EXPECT_TRUE(summary.usable()) << summary.BriefReport();
      // |x - x*| <= |g| / lambda_min(A) with lambda_min >= 1; the line searches of fixed
      // tolerance may end the run with a zero step slightly before min_gradient.
      EXPECT_LT((x - f.minimiser()).norm(), 1e-5)
          << summary.algorithm << " " << ToString(search) << ": " << summary.BriefReport();
    }
  }
}

TEST(ConjugateGradient, WithCharalambousSearchBeatsTenEpochsPerDimensionOnTheQuadratic) {
  // Conjugate directions: at most n steps with exact searches; allow 3n for the inexact one.
  for (ConjugateGradientUpdate update : kUpdates) {
    testing::Quadratic f;
    Vector x = Vector::Zero(10);
    StoppingCriteria stopping;
    stopping.min_gradient = 1e-6;
    const TrainingSummary summary = MinimizeConjugateGradient(
        f, update, LineSearchType::kCharalambous, LineSearchOptions{}, stopping, &x);
    EXPECT_EQ(summary.stop_reason, StopReason::kMinGradient) << summary.BriefReport();
    EXPECT_LE(summary.epochs, 30) << summary.algorithm;
  }
}

TEST(ConjugateGradient, EveryUpdateReachesTheRosenbrockAndWoodMinima) {
  for (ConjugateGradientUpdate update : kUpdates) {
    StoppingCriteria stopping;
    stopping.max_epochs = 5000;
    testing::Rosenbrock rosenbrock;
    Vector x{{-1.2, 1.0}};
    // With MATLAB's default delta 0.01 and scale_tol 20, srchcha returns a = 0 (kMinStep) in the
    // curved valleys 0.02-0.04 from the minimum (R2012b behaviour, the first trial and the
    // interval tolerance being lengths along the unit direction); a finer search gets to 1e-4.
    LineSearchOptions fine;
    fine.delta = 1e-6;
    fine.scale_tolerance = 1000;
    TrainingSummary summary = MinimizeConjugateGradient(
        rosenbrock, update, LineSearchType::kCharalambous, fine, stopping, &x);
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    EXPECT_LT((x - Vector::Ones(2)).norm(), 1e-4) << summary.BriefReport();
    testing::Wood wood;
    Vector y{{-3.0, -1.0, -3.0, -1.0}};
    summary = MinimizeConjugateGradient(wood, update, LineSearchType::kCharalambous,
                                        fine, stopping, &y);
    EXPECT_TRUE(summary.usable()) << summary.BriefReport();
    EXPECT_LT((y - Vector::Ones(4)).norm(), 1e-4) << summary.BriefReport();
  }
}

TEST(ConjugateGradient, FirstEpochIsASteepestDescentLineSearch) {
  testing::Rosenbrock f;
  const Vector x0{{-1.2, 1.0}};
  double cost0 = 0.0;
  Vector g0(2);
  f.Evaluate(x0, &cost0, &g0);
  Vector x = x0;
  StoppingCriteria stopping;
  stopping.max_epochs = 1;
  const TrainingSummary summary = MinimizeConjugateGradient(
      f, ConjugateGradientUpdate::kFletcherReeves, LineSearchType::kCharalambous,
      LineSearchOptions{}, stopping, &x);
  const Vector moved = x - x0;
  EXPECT_NEAR(moved.normalized().dot(-g0.normalized()), 1.0, 1e-12);
  // MATLAB R2012b searches along the unit direction -g / |g|: the step is the distance moved.
  EXPECT_NEAR(moved.norm(), summary.record[1].step, 1e-12);
  EXPECT_LT(summary.record[1].cost, cost0);
}

}  // namespace
}  // namespace propsense::train
