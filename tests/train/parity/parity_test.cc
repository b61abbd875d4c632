// MATLAB parity, epoch by epoch (issue 13 part 2): every trainer's first epochs on a small
// tansig/purelin network from fixed weights, against the plain reference of the published
// algorithms in matlab_reference.h (not libtrain's code). Performance to 1e-10 relative, weights
// to 1e-9 relative to their size. libtrain's defaults follow R2012b and later (minimizer.h);
// MatlabLegacy2002Options keeps the 2002 forms the Legacy2002 tests pin. A trainer found to depart
// gets its test skipped with GTEST_SKIP naming the departure until it is fixed; the reference
// stays the truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "propsense/train/line_search.h"
#include "propsense/train/minimizer.h"
#include "propsense/train/network.h"
#include "propsense/train/network_objective.h"
#include "train/parity/matlab_reference.h"

namespace propsense::train {
namespace {

using parity::Trajectory;

constexpr int kEpochs = 10;
constexpr double kPerfTolerance = 1e-10;    // relative
constexpr double kWeightTolerance = 1e-9;  // relative to max(1, |x|_inf)

// 1-2-1 tansig/purelin (7 weights, so the every-N-epochs restarts fall inside 10 epochs), eight
// samples of a smooth curve on [-1, 1] (the mapminmax range).
struct Fixture {
  parity::TinyProblem reference;
  NetworkSpec spec;
  Vector x0;
  Fixture(int inputs, int hidden) {
    reference.inputs = inputs;
    reference.hidden = hidden;
    reference.outputs = 1;
    const int samples = 8;
    reference.p.resize(inputs, samples);
    reference.t.resize(1, samples);
    for (int q = 0; q < samples; ++q) {
      const double u = -1.0 + 2.0 * q / (samples - 1);
      for (int j = 0; j < inputs; ++j) reference.p(j, q) = j == 0 ? u : std::cos(2.0 * u + j);
      reference.t(0, q) = 0.8 * std::sin(3.0 * u) + 0.1 * u * u;
    }
    spec.num_inputs = inputs;
    spec.hidden_sizes = {hidden};
    spec.num_outputs = 1;
    x0.resize(reference.num_parameters());
    // Fixed, unremarkable starting weights (no symmetry between the hidden neurons).
    for (Eigen::Index i = 0; i < x0.size(); ++i) {
      x0[i] = 0.9 * std::sin(1.7 * static_cast<double>(i) + 0.3);
    }
  }
};

Fixture Small() { return Fixture(1, 2); }

MinimizerOptions Options(Algorithm algorithm) {
  MinimizerOptions options;
  options.algorithm = algorithm;
  options.stopping.min_gradient = 0.0;
  options.stopping.max_fail = 0;
  return options;
}

std::string Describe(const Vector& x) {
  std::ostringstream out;
  out.precision(17);
  for (Eigen::Index i = 0; i < x.size(); ++i) out << (i ? " " : "") << x[i];
  return out.str();
}

// Runs libtrain for 1..epochs epochs from the fixture's weights and compares the performance of
// every epoch (from the record) and the weights after each epoch count with the reference.
void ExpectParity(const Fixture& fixture, const MinimizerOptions& options, const Trajectory& ref,
                  int epochs = kEpochs) {
  ASSERT_GE(static_cast<int>(ref.perf.size()), epochs + 1);
  NetworkObjective objective(fixture.spec, fixture.reference.p, fixture.reference.t);
  {
    Vector x = fixture.x0;
    MinimizerOptions run = options;
    run.stopping.max_epochs = epochs;
    const TrainingSummary summary = Minimize(objective, run, &x);
    ASSERT_TRUE(summary.usable()) << summary.message;
    ASSERT_EQ(summary.epochs, epochs) << summary.message;
    ASSERT_EQ(static_cast<int>(summary.record.size()), epochs + 1);
    for (int k = 0; k <= epochs; ++k) {
      const double want = ref.perf[static_cast<std::size_t>(k)];
      EXPECT_NEAR(summary.record[static_cast<std::size_t>(k)].cost, want,
                  kPerfTolerance * std::abs(want))
          << "performance at epoch " << k;
    }
  }
  for (int k = 1; k <= epochs; ++k) {
    Vector x = fixture.x0;
    MinimizerOptions run = options;
    run.stopping.max_epochs = k;
    Minimize(objective, run, &x);
    const Vector& want = ref.x[static_cast<std::size_t>(k)];
    const double scale = std::max(1.0, want.lpNorm<Eigen::Infinity>());
    EXPECT_LE((x - want).lpNorm<Eigen::Infinity>(), kWeightTolerance * scale)
        << "weights after " << k << " epochs\n  libtrain  " << Describe(x) << "\n  reference "
        << Describe(want);
  }
}

// The reference itself: its gradient and Jacobian agree with central differences, and its
// performance with libtrain's objective (so a trajectory mismatch is the trainer's, not the
// network's).
TEST(MatlabParityReference, GradientJacobianAndPerformanceAreConsistent) {
  for (const Fixture& fixture : {Fixture(1, 2), Fixture(2, 3)}) {
    const auto& f = fixture.reference;
    const Vector& x = fixture.x0;
    const Vector g = f.Gradient(x);
    Vector r;
    Matrix jac;
    f.Jacobian(x, &r, &jac);
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double h = 1e-6;
      Vector xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      EXPECT_NEAR(g[i], (f.Perf(xp) - f.Perf(xm)) / (2 * h), 1e-8);
      Vector rp, rm;
      f.Jacobian(xp, &rp, nullptr);
      f.Jacobian(xm, &rm, nullptr);
      EXPECT_LE((jac.col(i) - (rp - rm) / (2 * h)).lpNorm<Eigen::Infinity>(), 1e-8);
    }
    NetworkObjective objective(fixture.spec, f.p, f.t);
    double cost = 0;
    Vector gradient;
    ASSERT_TRUE(objective.Evaluate(x, &cost, &gradient));
    EXPECT_NEAR(cost, f.Perf(x), 1e-15 * f.Perf(x));
    EXPECT_LE((gradient - g).lpNorm<Eigen::Infinity>(), 1e-14);
  }
}

// Two forms written independently agree: trainoss's Battiti direction is BFGS's from H = I after
// one update, so with srchbac (which ignores the delta the trainers pass) both make the same
// first two steps.
TEST(MatlabParityReference, OneStepSecantMatchesBfgsOverTwoEpochs) {
  const Fixture fixture = Small();
  for (parity::Search search : {parity::Search::kBac}) {
    const Trajectory bfgs = parity::TrainBfg(fixture.reference, fixture.x0, 2, search);
    const Trajectory oss = parity::TrainOss(fixture.reference, fixture.x0, 2, search);
    for (int k = 1; k <= 2; ++k) {
      EXPECT_NEAR(oss.perf[k], bfgs.perf[k], 1e-13 * bfgs.perf[k]);
      EXPECT_LE((oss.x[k] - bfgs.x[k]).lpNorm<Eigen::Infinity>(), 1e-12);
    }
  }
}

// trainlm's mean-normalised (R2012b) step with mu equals the summed step with m mu, epoch by
// epoch (the mu updates are multiplicative), so the normalisation is the only difference.
TEST(MatlabParityReference, MeanNormalisedLmIsTheSumStepWithScaledMu) {
  const Fixture fixture = Small();
  const double m = fixture.reference.num_errors();
  parity::LmParams mean_form, sum_form;
  sum_form.mu = m * mean_form.mu;
  sum_form.mu_max = m * mean_form.mu_max;
  const Trajectory a = parity::TrainLm(fixture.reference, fixture.x0, kEpochs, true, mean_form);
  const Trajectory b = parity::TrainLm(fixture.reference, fixture.x0, kEpochs, false, sum_form);
  for (int k = 1; k <= kEpochs; ++k) EXPECT_NEAR(a.perf[k], b.perf[k], 1e-12 * b.perf[k]);
}

// Every reference search returns E and grad E of the point it moved to, and never a higher cost.
TEST(MatlabParityReference, LineSearchesReturnTheirPointsCostAndGradient) {
  const Fixture fixture = Small();
  const auto& f = fixture.reference;
  for (parity::Search search : {parity::Search::kCha, parity::Search::kCha2002,
                                parity::Search::kBac, parity::Search::kGol, parity::Search::kBre}) {
    const Vector& x = fixture.x0;
    const Vector g0 = f.Gradient(x);
    for (double length : {0.05, 1.0, 20.0}) {  // short, about right, far too long
      const Vector d = -length * g0 / g0.norm();
      Vector g = g0;
      double perf = f.Perf(x), delta = 0.01, tol = 0.01 / 20;
      const double a = parity::RunSearch(search, f, x, d, &g, &perf, g0.dot(d), &delta, &tol,
                                         0.0, parity::LineParams{});
      EXPECT_GT(a, 0.0) << static_cast<int>(search) << " length " << length;
      EXPECT_LE(perf, f.Perf(x));
      EXPECT_NEAR(perf, f.Perf(x + a * d), 1e-15);
      EXPECT_LE((g - f.Gradient(x + a * d)).lpNorm<Eigen::Infinity>(), 1e-15);
      EXPECT_GE(delta, 0.01);
      if (search == parity::Search::kCha2002) {
        EXPECT_LE(tol, delta / 20);  // NNT 4 only ever decreases tol
      } else {
        EXPECT_NEAR(tol, delta / 20, 1e-15 * delta);
      }
    }
  }
}

// --- gradient descent family ---------------------------------------------------------------------

TEST(MatlabParity, TraingdFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kGradientDescent),
               parity::TrainGd(fixture.reference, fixture.x0, kEpochs));
}

TEST(MatlabParity, TraingdmFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kGradientDescentMomentum),
               parity::TrainGdm(fixture.reference, fixture.x0, kEpochs));
}

TEST(MatlabParity, TraingdaFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kGradientDescentAdaptive),
               parity::TrainGdAdaptive(fixture.reference, fixture.x0, kEpochs, false));
}

// A learning rate large enough that some epochs are rejected (perf2 / perf > max_perf_inc).
TEST(MatlabParity, TraingdaWithRejectedEpochs) {
  const Fixture fixture = Small();
  parity::GdParams params;
  params.lr = 2.0;
  std::vector<double> lrs;
  const Trajectory ref =
      parity::TrainGdAdaptive(fixture.reference, fixture.x0, kEpochs, false, params, &lrs);
  bool rejected = false;
  for (std::size_t k = 1; k < lrs.size(); ++k) rejected |= lrs[k] < lrs[k - 1];
  ASSERT_TRUE(rejected) << "the case must exercise a rejected epoch";
  MinimizerOptions options = Options(Algorithm::kGradientDescentAdaptive);
  options.gradient_descent.learning_rate = params.lr;
  ExpectParity(fixture, options, ref);
}

TEST(MatlabParity, TraingdxFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kGradientDescentAdaptiveMomentum),
               parity::TrainGdAdaptive(fixture.reference, fixture.x0, kEpochs, true));
}

TEST(MatlabParity, TraingdxWithRejectedEpochs) {
  const Fixture fixture = Small();
  parity::GdParams params;
  params.lr = 2.0;
  std::vector<double> lrs;
  const Trajectory ref =
      parity::TrainGdAdaptive(fixture.reference, fixture.x0, kEpochs, true, params, &lrs);
  bool rejected = false;
  for (std::size_t k = 1; k < lrs.size(); ++k) rejected |= lrs[k] < lrs[k - 1];
  ASSERT_TRUE(rejected) << "the case must exercise a rejected epoch";
  MinimizerOptions options = Options(Algorithm::kGradientDescentAdaptiveMomentum);
  options.gradient_descent.learning_rate = params.lr;
  ExpectParity(fixture, options, ref);
}

// --- trainrp -------------------------------------------------------------------------------------

TEST(MatlabParity, TrainrpFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kRprop),
               parity::TrainRp(fixture.reference, fixture.x0, kEpochs));
}

// --- trainscg ------------------------------------------------------------------------------------

TEST(MatlabParity, TrainscgFirstEpochs) {
  const Fixture fixture = Small();
  // Nine epochs: they include both restarts (after the steps of epochs 0 and 7, N = 7), and SCG's
  // curvature probe divides gradient rounding by sigma_k = sigma / |p|, so two correct
  // implementations drift apart by ~1e-11 per epoch here (measured 2.4e-11 up to epoch 9,
  // 1.2e-10 at epoch 10, with libtrain's restart phase switched into this reference).
  ExpectParity(fixture, Options(Algorithm::kScaledConjugateGradient),
               parity::TrainScg(fixture.reference, fixture.x0, kEpochs), 9);
}

// --- conjugate gradient with srchcha (the CG default) --------------------------------------------

TEST(MatlabParity, TraincgfSrchchaFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kConjugateGradientFletcherReeves),
               parity::TrainCg(fixture.reference, fixture.x0, kEpochs,
                               parity::CgUpdate::kFletcherReeves, parity::Search::kCha));
}

TEST(MatlabParity, TraincgpSrchchaFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kConjugateGradientPolakRibiere),
               parity::TrainCg(fixture.reference, fixture.x0, kEpochs,
                               parity::CgUpdate::kPolakRibiere, parity::Search::kCha));
}

TEST(MatlabParity, TraincgbSrchchaFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kConjugateGradientPowellBeale),
               parity::TrainCg(fixture.reference, fixture.x0, kEpochs,
                               parity::CgUpdate::kPowellBeale, parity::Search::kCha));
}

// --- the other line searches, under traincgp (direction logic checked above) ---------------------

MinimizerOptions CgpWith(LineSearchType type) {
  MinimizerOptions options = Options(Algorithm::kConjugateGradientPolakRibiere);
  options.line_search = type;
  return options;
}

TEST(MatlabParity, SrchgolUnderTraincgp) {
  const Fixture fixture = Small();
  ExpectParity(fixture, CgpWith(LineSearchType::kGoldenSection),
               parity::TrainCg(fixture.reference, fixture.x0, kEpochs,
                               parity::CgUpdate::kPolakRibiere, parity::Search::kGol));
}

TEST(MatlabParity, SrchbreUnderTraincgp) {
  const Fixture fixture = Small();
  ExpectParity(fixture, CgpWith(LineSearchType::kBrent),
               parity::TrainCg(fixture.reference, fixture.x0, kEpochs,
                               parity::CgUpdate::kPolakRibiere, parity::Search::kBre));
}

TEST(MatlabParity, SrchbacUnderTraincgp) {
  const Fixture fixture = Small();
  ExpectParity(fixture, CgpWith(LineSearchType::kBacktracking),
               parity::TrainCg(fixture.reference, fixture.x0, kEpochs,
                               parity::CgUpdate::kPolakRibiere, parity::Search::kBac));
}

// The 2002 preset: NNT 4's traincgf with its srchcha (no abs() on the first-step estimate, no
// minimum-step guard, tol only ever decreased).
TEST(MatlabParity, TraincgfLegacy2002PresetFollowsNnt4) {
  const Fixture fixture = Small();
  MinimizerOptions options = MatlabLegacy2002Options(Algorithm::kConjugateGradientFletcherReeves);
  options.stopping.min_gradient = 0.0;
  options.stopping.max_fail = 0;
  ExpectParity(fixture, options,
               parity::TrainCg(fixture.reference, fixture.x0, kEpochs,
                               parity::CgUpdate::kFletcherReeves, parity::Search::kCha2002));
}

// --- libtrain's MATLAB line searches inside the reference trainers ---------------------------

// The reference trainers' direction logic with libtrain's stateful LineSearch (on libtrain's
// objective) in place of the reference searches: the trajectory must be the reference's. This is
// what each trainer gets once it carries a LineSearchState (delta, tol, ch_perf) and calls the
// stateful overload; the trainers' own departures are what the skipped tests above still name.
parity::SearchFunction LibtrainSearch(NetworkObjective* objective,
                                      LineSearchOptions::MatlabRelease release) {
  return [objective, release](parity::Search search, const Vector& x, const Vector& d, Vector* g,
                              double* perf, double, double* delta, double* tol, double ch_perf) {
    LineSearchType type = LineSearchType::kCharalambous;
    if (search == parity::Search::kBac) type = LineSearchType::kBacktracking;
    if (search == parity::Search::kGol) type = LineSearchType::kGoldenSection;
    if (search == parity::Search::kBre) type = LineSearchType::kBrent;
    LineSearchOptions options;
    options.matlab_release = release;
    LineSearchState state = LineSearchState::Start(options);
    state.delta = *delta;
    state.tolerance = *tol;
    state.cost_change = ch_perf;
    Vector x_new, g_new;
    const LineSearchResult found =
        LineSearch(type, options, *objective, x, d, *perf, *g, &state, &x_new, &g_new);
    *delta = state.delta;
    *tol = state.tolerance;
    *perf = found.cost;
    *g = g_new;
    return found.step;
  };
}

void ExpectSameTrajectory(const Trajectory& got, const Trajectory& want,
                          const std::string& label) {
  ASSERT_EQ(got.perf.size(), want.perf.size()) << label;
  for (std::size_t k = 0; k < want.perf.size(); ++k) {
    EXPECT_NEAR(got.perf[k], want.perf[k], kPerfTolerance * std::abs(want.perf[k]))
        << label << " performance at epoch " << k;
    const double scale = std::max(1.0, want.x[k].lpNorm<Eigen::Infinity>());
    EXPECT_LE((got.x[k] - want.x[k]).lpNorm<Eigen::Infinity>(), kWeightTolerance * scale)
        << label << " weights after " << k << " epochs";
  }
}

TEST(MatlabParityLineSearch, LibtrainSearchesGiveTheReferenceTrainersTrajectories) {
  using R = LineSearchOptions::MatlabRelease;
  for (const Fixture& fixture : {Fixture(1, 2), Fixture(2, 3)}) {
    const auto& f = fixture.reference;
    NetworkObjective objective(fixture.spec, f.p, f.t);
    const auto r2012b = LibtrainSearch(&objective, R::kR2012b);
    const auto nnt4 = LibtrainSearch(&objective, R::kNnt4);
    const parity::LineParams q;
    struct CgCase {
      parity::CgUpdate update;
      parity::Search search;
      const parity::SearchFunction* searcher;
      const char* name;
    };
    for (const CgCase& c : {CgCase{parity::CgUpdate::kFletcherReeves, parity::Search::kCha,
                                   &r2012b, "traincgf/srchcha"},
                            CgCase{parity::CgUpdate::kPolakRibiere, parity::Search::kCha,
                                   &r2012b, "traincgp/srchcha"},
                            CgCase{parity::CgUpdate::kPowellBeale, parity::Search::kCha, &r2012b,
                                   "traincgb/srchcha"},
                            CgCase{parity::CgUpdate::kPolakRibiere, parity::Search::kGol,
                                   &r2012b, "traincgp/srchgol"},
                            CgCase{parity::CgUpdate::kPolakRibiere, parity::Search::kBre,
                                   &r2012b, "traincgp/srchbre"},
                            CgCase{parity::CgUpdate::kPolakRibiere, parity::Search::kBac,
                                   &r2012b, "traincgp/srchbac"},
                            CgCase{parity::CgUpdate::kFletcherReeves, parity::Search::kCha2002,
                                   &nnt4, "traincgf/srchcha NNT 4"}}) {
      ExpectSameTrajectory(
          parity::TrainCg(f, fixture.x0, kEpochs, c.update, c.search, q, *c.searcher),
          parity::TrainCg(f, fixture.x0, kEpochs, c.update, c.search), c.name);
    }
    ExpectSameTrajectory(
        parity::TrainBfg(f, fixture.x0, kEpochs, parity::Search::kBac, q, r2012b),
        parity::TrainBfg(f, fixture.x0, kEpochs, parity::Search::kBac), "trainbfg/srchbac");
    ExpectSameTrajectory(
        parity::TrainOss(f, fixture.x0, kEpochs, parity::Search::kBac, q, r2012b),
        parity::TrainOss(f, fixture.x0, kEpochs, parity::Search::kBac), "trainoss/srchbac");
  }
}

// --- quasi-Newton with srchbac (their default) ---------------------------------------------------

TEST(MatlabParity, TrainbfgSrchbacFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kBfgs),
               parity::TrainBfg(fixture.reference, fixture.x0, kEpochs, parity::Search::kBac));
}

TEST(MatlabParity, TrainossSrchbacFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kOneStepSecant),
               parity::TrainOss(fixture.reference, fixture.x0, kEpochs, parity::Search::kBac));
}

// --- Levenberg-Marquardt and Bayesian regularisation ---------------------------------------------

TEST(MatlabParity, TrainlmR2012bFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kLevenbergMarquardt),
               parity::TrainLm(fixture.reference, fixture.x0, kEpochs, true));
}

// The 2002 preset keeps the pre-R2012b step, -(J^T J + mu I) \\ J^T e with plain sums (NNT 4's
// and the 2008 trainlm).
TEST(MatlabParity, TrainlmLegacy2002PresetKeepsTheSumStep) {
  const Fixture fixture = Small();
  MinimizerOptions options = MatlabLegacy2002Options(Algorithm::kLevenbergMarquardt);
  options.stopping.min_gradient = 0.0;
  options.stopping.max_fail = 0;
  ExpectParity(fixture, options, parity::TrainLm(fixture.reference, fixture.x0, kEpochs, false));
}

// The epoch in which mu passes mu_max counts (weights unchanged) and the run stops at the next
// epoch's test mu >= mu_max. The case: a start where the first trial at mu fails, with mu_max
// between mu and mu * mu_inc, so MATLAB reports one epoch.
TEST(MatlabParity, TrainlmCountsTheEpochInWhichMuPassesMuMax) {
  const Fixture fixture = Small();
  parity::LmParams params;
  Vector start;
  bool found = false;
  for (double stretch : {1.0, 2.0, 3.0, 5.0, 8.0}) {
    for (double mu : {1e-12, 1e-9, 1e-6, 1e-3}) {
      params.mu = mu;
      params.mu_max = 5.0 * mu;  // one failure (mu *= 10) passes it
      start = stretch * fixture.x0;
      if (parity::TrainLmEpochsToMuMax(fixture.reference, start, 5, true, params) == 1) {
        found = true;
        break;
      }
    }
    if (found) break;
  }
  ASSERT_TRUE(found) << "no start found whose first trainlm trial fails";
  NetworkObjective objective(fixture.spec, fixture.reference.p, fixture.reference.t);
  MinimizerOptions options = Options(Algorithm::kLevenbergMarquardt);
  options.levenberg_marquardt.mu = params.mu;
  options.levenberg_marquardt.mu_max = params.mu_max;
  options.stopping.max_epochs = 5;
  Vector x = start;
  const TrainingSummary summary = Minimize(objective, options, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kMuMax) << summary.message;
  EXPECT_EQ(summary.epochs, 1) << "MATLAB counts the epoch in which mu passed mu_max";
  EXPECT_EQ(x, start) << "that epoch leaves the weights unchanged";
}

TEST(MatlabParity, TrainbrFirstEpochs) {
  const Fixture fixture = Small();
  ExpectParity(fixture, Options(Algorithm::kBayesianRegularization),
               parity::TrainBr(fixture.reference, fixture.x0, kEpochs, true));
}

// trainbr as trainlm: the epoch in which mu passes mu_max counts (weights, gamma, alpha and beta
// unchanged) and the run stops at the next epoch's test mu >= mu_max.
TEST(MatlabParity, TrainbrCountsTheEpochInWhichMuPassesMuMax) {
  const Fixture fixture = Small();
  constexpr int kMaxEpochs = 8;
  parity::LmParams params;
  Vector start;
  parity::Trajectory reference;
  bool found = false;
  for (double stretch : {1.0, 2.0, 3.0, 5.0, 8.0}) {
    for (double mu : {1e-12, 1e-9, 1e-6, 1e-3, 1e-1}) {
      params.mu = mu;
      params.mu_max = 5.0 * mu;  // one failure (mu *= 10) passes it
      start = stretch * fixture.x0;
      reference = parity::TrainBr(fixture.reference, start, kMaxEpochs, true, params);
      if (static_cast<int>(reference.perf.size()) < kMaxEpochs + 1) {
        found = true;
        break;
      }
    }
    if (found) break;
  }
  ASSERT_TRUE(found) << "no start found where a trainbr epoch passes mu_max";
  const int reported = static_cast<int>(reference.perf.size()) - 1;
  ASSERT_GE(reported, 1);
  // The counted epoch left the weights where the epoch before had them.
  EXPECT_EQ(reference.x[static_cast<std::size_t>(reported)],
            reference.x[static_cast<std::size_t>(reported - 1)]);
  NetworkObjective objective(fixture.spec, fixture.reference.p, fixture.reference.t);
  MinimizerOptions options = Options(Algorithm::kBayesianRegularization);
  options.initial_mu = params.mu;  // trainbr's mu (0.005 by default) is the initial_mu option
  options.levenberg_marquardt.mu_max = params.mu_max;
  options.stopping.max_epochs = kMaxEpochs;
  Vector x = start;
  const TrainingSummary summary = Minimize(objective, options, &x);
  EXPECT_EQ(summary.stop_reason, StopReason::kMuMax) << summary.message;
  EXPECT_EQ(summary.epochs, reported) << "MATLAB counts the epoch in which mu passed mu_max";
  const Vector& want = reference.x.back();
  EXPECT_LE((x - want).lpNorm<Eigen::Infinity>(),
            kWeightTolerance * std::max(1.0, want.lpNorm<Eigen::Infinity>()));
  ASSERT_EQ(static_cast<int>(summary.record.size()), reported + 1);
  EXPECT_EQ(summary.record.back().step, 0.0);
}

// The 2002 preset keeps NNT 4's gamma from the J^T J of the epoch's start.
TEST(MatlabParity, TrainbrLegacy2002PresetKeepsTheStartJacobian) {
  const Fixture fixture = Small();
  MinimizerOptions options = MatlabLegacy2002Options(Algorithm::kBayesianRegularization);
  options.stopping.min_gradient = 0.0;
  options.stopping.max_fail = 0;
  ExpectParity(fixture, options, parity::TrainBr(fixture.reference, fixture.x0, kEpochs, false));
}

// --- a second shape, for the trainers whose restart period (N = 13) then lies beyond 10 epochs ---

TEST(MatlabParity, TwoInputNetworkScgAndCgp) {
  const Fixture fixture(2, 3);
  // Nine SCG epochs, as in TrainscgFirstEpochs: SCG's curvature probe amplifies rounding, and an
  // -O1 sanitizer build (other contraction and inlining) reached 1.3e-10 relative at epoch 10.
  ExpectParity(fixture, Options(Algorithm::kScaledConjugateGradient),
               parity::TrainScg(fixture.reference, fixture.x0, kEpochs), 9);
  ExpectParity(fixture, Options(Algorithm::kConjugateGradientPolakRibiere),
               parity::TrainCg(fixture.reference, fixture.x0, kEpochs,
                               parity::CgUpdate::kPolakRibiere, parity::Search::kCha));
}

// --- initnw --------------------------------------------------------------------------------------

// MATLAB initnw/calcnw on a layer of S neurons fed by R inputs in [-1, 1] (mapminmax): rows of
// magnitude wMag = 0.7 S^(1/R) (Nguyen & Widrow 1990), biases wMag linspace(-1, 1, S) sign(w_i1),
// both then mapped from [-1, 1] to the transfer function's active region [n1, n2]: times
// (n2 - n1) / 2, plus (n1 + n2) / 2 on the biases; tansig's region is [-2, 2], logsig's [-4, 4].
// A purelin layer has no finite active region and gets rands: weights and biases uniform in
// [-1, 1].
// libtrain's Initialization::kNguyenWidrowMatlab is this; kNguyenWidrow stays the paper's
// 0.7 S^(1/R) without the active-region mapping.
TEST(MatlabParity, InitnwHiddenLayerFollowsCalcnw) {
  for (const auto& [activation, half_width] :
       {std::pair{Activation::kTanh, 2.0}, std::pair{Activation::kLogistic, 4.0}}) {
    NetworkSpec spec;
    spec.num_inputs = 2;
    spec.hidden_sizes = {5};
    spec.hidden_activations = {activation};
    spec.num_outputs = 1;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      InitializationOptions init;
      init.method = Initialization::kNguyenWidrowMatlab;
      init.seed = seed;
      Network net(spec);
      net.Initialize(init);
      const Matrix w = net.weights(0);
      const Vector b = net.bias(0);
      const double s = 5, r = 2;
      const double magnitude = half_width * 0.7 * std::pow(s, 1.0 / r);
      for (int i = 0; i < 5; ++i) {
        EXPECT_NEAR(w.row(i).norm(), magnitude, 1e-12) << "seed " << seed << " neuron " << i;
        const double spread = -1.0 + 2.0 * i / (s - 1);
        const double sign = w(i, 0) > 0 ? 1.0 : (w(i, 0) < 0 ? -1.0 : 0.0);
        EXPECT_NEAR(b[i], magnitude * spread * sign, 1e-12) << "seed " << seed << " neuron " << i;
      }
    }
  }
}

TEST(MatlabParity, InitnwPurelinOutputLayerUsesRands) {
  NetworkSpec spec;
  spec.num_inputs = 2;
  spec.hidden_sizes = {30};
  spec.num_outputs = 3;
  double largest = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    InitializationOptions init;
    init.method = Initialization::kNguyenWidrowMatlab;
    init.seed = seed;
    Network net(spec);
    net.Initialize(init);
    largest = std::max({largest, net.weights(1).lpNorm<Eigen::Infinity>(),
                        net.bias(1).lpNorm<Eigen::Infinity>()});
  }
  // 20 x 93 uniform draws on [-1, 1]: the largest is above 0.9 with probability 1 - 0.95^1860.
  EXPECT_LE(largest, 1.0);
  EXPECT_GT(largest, 0.9);
}

}  // namespace
}  // namespace propsense::train
