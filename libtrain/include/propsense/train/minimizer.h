#pragma once
// One entry point for every batch trainer: Minimize(f, options, &x, hooks). Defaults are
// MATLAB's shallow-network toolbox defaults (training-reference §2) unless noted.
#include <optional>
#include <string>
#include <string_view>

#include "propsense/train/bayesian_regularization.h"
#include "propsense/train/bfgs.h"
#include "propsense/train/conjugate_gradient.h"
#include "propsense/train/gradient_descent.h"
#include "propsense/train/lbfgs.h"
#include "propsense/train/levenberg_marquardt.h"
#include "propsense/train/line_search.h"
#include "propsense/train/objective.h"
#include "propsense/train/one_step_secant.h"
#include "propsense/train/rprop.h"
#include "propsense/train/scaled_conjugate_gradient.h"
#include "propsense/train/training.h"

namespace propsense::train {

enum class Algorithm {
  kGradientDescent,               // traingd
  kGradientDescentMomentum,       // traingdm
  kGradientDescentAdaptive,       // traingda
  kGradientDescentAdaptiveMomentum,  // traingdx
  kRprop,                         // trainrp
  kConjugateGradientFletcherReeves,  // traincgf
  kConjugateGradientPolakRibiere,    // traincgp
  kConjugateGradientPowellBeale,     // traincgb
  kScaledConjugateGradient,       // trainscg (Møller 1993)
  kOneStepSecant,                 // trainoss
  kLevenbergMarquardt,            // trainlm
  kBayesianRegularization,        // trainbr (MacKay; LM inner step)
  kBfgs,                          // trainbfg
  kLbfgs,                         // NLopt LD_LBFGS
};
// Short CLI names: gd gdm gda gdx rprop cgf cgp cgb scg oss lm br bfgs lbfgs.
std::string_view ToString(Algorithm algorithm);
// MATLAB function name, e.g. "trainscg"; "nlopt_lbfgs" for kLbfgs.
std::string_view MatlabName(Algorithm algorithm);
// Accepts the short names and the MATLAB names; nullopt when unknown.
std::optional<Algorithm> AlgorithmFromString(std::string_view name);
bool NeedsLeastSquares(Algorithm algorithm);  // LM and BR
// Defaults used when StoppingCriteria leaves min_gradient / max_fail unset (training-reference
// §2a; 1e-6 for L-BFGS, as trainbfg).
double DefaultMinGradient(Algorithm algorithm);
int DefaultMaxFail(Algorithm algorithm);  // 6, or 0 for trainbr
// Line search used when MinimizerOptions::line_search is unset: srchcha for the CG family,
// srchbac for BFGS and OSS; nullopt for algorithms without a line search.
std::optional<LineSearchType> DefaultLineSearch(Algorithm algorithm);

struct MinimizerOptions {
  Algorithm algorithm = Algorithm::kScaledConjugateGradient;
  StoppingCriteria stopping;
  // Unset: srchcha for the CG family, srchbac for BFGS and OSS.
  std::optional<LineSearchType> line_search;
  LineSearchOptions line_search_options;
  GradientDescentOptions gradient_descent;
  RpropOptions rprop;
  ScaledConjugateGradientOptions scg;
  // trainlm uses levenberg_marquardt as is; trainbr uses its mu_decrease/mu_increase/mu_max.
  // initial_mu, when set, overrides the first mu of both; unset, trainlm starts from
  // levenberg_marquardt.mu (0.001) and trainbr from 0.005.
  LevenbergMarquardtOptions levenberg_marquardt;
  std::optional<double> initial_mu;
  LbfgsOptions lbfgs;
  bool IsValid(std::string* error) const;
};

// Defaults of MATLAB's 2002 toolbox (NNT 4) for reproducing papers of that era
// (training-reference §2a notes): the CG family (traincgf/p/b) used epochs 100, max_fail 5 and
// min_grad 1e-6, and stopped at numFail > max_fail, one epoch later than today's
// val_fail >= max_fail; the preset therefore sets max_fail = 6 to give the 2002 stopping epoch,
// and NNT 4's srchcha (line_search_options.matlab_release = kNnt4). trainlm and trainbr get
// LevenbergMarquardtRelease::kLegacy (the plain-sum step, gamma from the epoch's start). Other
// algorithms get today's defaults.
MinimizerOptions MatlabLegacy2002Options(Algorithm algorithm);

// MATLAB's 2008 toolbox (NNT 6): today's defaults except trainlm's plain-sum step
// (J^T J + mu I) dx = -J^T e and trainbr's gamma from the J^T J of the epoch's start
// (LevenbergMarquardtRelease::kLegacy), the two departures of R2012b from it that the 2008
// sources we checked show (trainscg v6 is R2012b's; training-reference §2).
MinimizerOptions Matlab2008Options(Algorithm algorithm);

// Minimises f from *x (updated in place to the returned solution: the best-validation iterate
// when validation stopping is active, else the last accepted iterate). Never throws for
// numerical trouble: the summary says what happened. LM/BR need f to be a LeastSquaresFunction
// (kInvalidOptions otherwise).
TrainingSummary Minimize(DifferentiableFunction& f, const MinimizerOptions& options, Vector* x,
                         const TrainingHooks& hooks = {});

}  // namespace propsense::train
