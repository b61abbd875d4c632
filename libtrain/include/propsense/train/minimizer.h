#pragma once
// One entry point for every batch trainer: Minimize(f, options, &x, hooks). Defaults are
// MATLAB's shallow-network toolbox defaults (training-reference §2) unless noted.
#include <optional>
#include <string>
#include <string_view>

#include "propsense/train/objective.h"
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

enum class LineSearchType {
  kCharalambous,   // srchcha: cubic interpolation + sectioning (CG default)
  kBacktracking,   // srchbac: Dennis & Schnabel (BFGS / OSS default)
  kGoldenSection,  // srchgol
  kBrent,          // srchbre
};
std::string_view ToString(LineSearchType type);
std::optional<LineSearchType> LineSearchTypeFromString(std::string_view name);

struct LineSearchOptions {  // training-reference §2b
  double scale_tolerance = 20.0;  // scal_tol: tolerance = delta / scal_tol
  double alpha = 0.001;           // sufficient decrease
  double beta = 0.1;              // sufficiently large step
  double delta = 0.01;            // initial step of interval location
  double gamma = 0.1;             // srchcha: guard against tiny reductions
  double low_limit = 0.1;         // srchbac
  double up_limit = 0.5;          // srchbac
  double max_step = 100.0;        // srchbac
  double min_step = 1.0e-6;       // srchbac
  double bmax = 26.0;             // srchbre, srchgol
  bool IsValid(std::string* error) const;
};

struct GradientDescentOptions {
  double learning_rate = 0.01;    // lr
  double momentum = 0.9;          // mc (gdm, gdx)
  double lr_increase = 1.05;      // lr_inc (gda, gdx)
  double lr_decrease = 0.7;       // lr_dec (gda, gdx)
  double max_perf_increase = 1.04;  // max_perf_inc (gda, gdx)
  bool IsValid(std::string* error) const;
};

struct RpropOptions {             // trainrp defaults
  double delta_increase = 1.2;    // delt_inc (eta+)
  double delta_decrease = 0.5;    // delt_dec (eta-)
  double delta_initial = 0.07;    // delta0
  double delta_max = 50.0;        // deltamax
  double delta_min = 0.0;
  // Prechelt (Proben1 1994): Delta0 drawn uniformly per weight in [low, high] when > 0.
  double delta_initial_random_low = 0.0;
  double delta_initial_random_high = 0.0;
  unsigned seed = 1;              // for the random Delta0 draw
  static RpropOptions Proben1Linear();  // eta+ 1.2, Delta0 in [0.005, 0.02], max 50, min 0
  static RpropOptions Proben1Mlp();     // eta+ 1.1, Delta0 in [0.05, 0.2], max 50, min 0
  bool IsValid(std::string* error) const;
};

struct ScaledConjugateGradientOptions {  // trainscg, Møller 1993
  double sigma = 5.0e-5;
  double lambda = 5.0e-7;
  bool IsValid(std::string* error) const;
};

struct LevenbergMarquardtOptions {  // trainlm (trainbr uses mu = 0.005)
  double mu = 0.001;
  double mu_decrease = 0.1;
  double mu_increase = 10.0;
  double mu_max = 1.0e10;
  bool IsValid(std::string* error) const;
};

struct LbfgsOptions {
  int history = 10;               // NLopt vector storage
  bool IsValid(std::string* error) const;
};

struct MinimizerOptions {
  Algorithm algorithm = Algorithm::kScaledConjugateGradient;
  StoppingCriteria stopping;
  // Unset: srchcha for the CG family, srchbac for BFGS and OSS.
  std::optional<LineSearchType> line_search;
  LineSearchOptions line_search_options;
  GradientDescentOptions gradient_descent;
  RpropOptions rprop;
  ScaledConjugateGradientOptions scg;
  // Unset mu: 0.001 for trainlm, 0.005 for trainbr.
  LevenbergMarquardtOptions levenberg_marquardt;
  std::optional<double> initial_mu;
  LbfgsOptions lbfgs;
  bool IsValid(std::string* error) const;
};

// Minimises f from *x (updated in place to the returned solution: the best-validation iterate
// when validation stopping is active, else the last accepted iterate). Never throws for
// numerical trouble: the summary says what happened. LM/BR need f to be a LeastSquaresFunction
// (kInvalidOptions otherwise).
TrainingSummary Minimize(DifferentiableFunction& f, const MinimizerOptions& options, Vector* x,
                         const TrainingHooks& hooks = {});

}  // namespace propsense::train
