#include "propsense/train/minimizer.h"

#include <array>
#include <utility>

#include "propsense/train/epoch_monitor.h"

namespace propsense::train {
namespace {

struct AlgorithmNames {
  Algorithm algorithm;
  std::string_view short_name;
  std::string_view matlab_name;
};

constexpr std::array<AlgorithmNames, 14> kAlgorithmNames{{
    {Algorithm::kGradientDescent, "gd", "traingd"},
    {Algorithm::kGradientDescentMomentum, "gdm", "traingdm"},
    {Algorithm::kGradientDescentAdaptive, "gda", "traingda"},
    {Algorithm::kGradientDescentAdaptiveMomentum, "gdx", "traingdx"},
    {Algorithm::kRprop, "rprop", "trainrp"},
    {Algorithm::kConjugateGradientFletcherReeves, "cgf", "traincgf"},
    {Algorithm::kConjugateGradientPolakRibiere, "cgp", "traincgp"},
    {Algorithm::kConjugateGradientPowellBeale, "cgb", "traincgb"},
    {Algorithm::kScaledConjugateGradient, "scg", "trainscg"},
    {Algorithm::kOneStepSecant, "oss", "trainoss"},
    {Algorithm::kLevenbergMarquardt, "lm", "trainlm"},
    {Algorithm::kBayesianRegularization, "br", "trainbr"},
    {Algorithm::kBfgs, "bfgs", "trainbfg"},
    {Algorithm::kLbfgs, "lbfgs", "nlopt_lbfgs"},
}};

const AlgorithmNames& Names(Algorithm algorithm) {
  for (const AlgorithmNames& names : kAlgorithmNames) {
    if (names.algorithm == algorithm) return names;
  }
  return kAlgorithmNames[0];
}

}  // namespace

std::string_view ToString(Algorithm algorithm) { return Names(algorithm).short_name; }

std::string_view MatlabName(Algorithm algorithm) { return Names(algorithm).matlab_name; }

std::optional<Algorithm> AlgorithmFromString(std::string_view name) {
  for (const AlgorithmNames& names : kAlgorithmNames) {
    if (name == names.short_name || name == names.matlab_name) return names.algorithm;
  }
  return std::nullopt;
}

bool NeedsLeastSquares(Algorithm algorithm) {
  return algorithm == Algorithm::kLevenbergMarquardt ||
         algorithm == Algorithm::kBayesianRegularization;
}

double DefaultMinGradient(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::kGradientDescent:
    case Algorithm::kGradientDescentMomentum:
    case Algorithm::kGradientDescentAdaptive:
    case Algorithm::kGradientDescentAdaptiveMomentum:
      return kGradientDescentMinGradient;
    case Algorithm::kRprop: return kRpropMinGradient;
    case Algorithm::kConjugateGradientFletcherReeves:
    case Algorithm::kConjugateGradientPolakRibiere:
    case Algorithm::kConjugateGradientPowellBeale: return kConjugateGradientMinGradient;
    case Algorithm::kScaledConjugateGradient: return kScaledConjugateGradientMinGradient;
    case Algorithm::kOneStepSecant: return kOneStepSecantMinGradient;
    case Algorithm::kLevenbergMarquardt: return kLevenbergMarquardtMinGradient;
    case Algorithm::kBayesianRegularization: return kBayesianRegularizationMinGradient;
    case Algorithm::kBfgs: return kBfgsMinGradient;
    case Algorithm::kLbfgs: return kLbfgsMinGradient;
  }
  return kScaledConjugateGradientMinGradient;
}

int DefaultMaxFail(Algorithm algorithm) {
  return algorithm == Algorithm::kBayesianRegularization ? 0 : 6;
}

std::optional<LineSearchType> DefaultLineSearch(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::kConjugateGradientFletcherReeves:
    case Algorithm::kConjugateGradientPolakRibiere:
    case Algorithm::kConjugateGradientPowellBeale: return LineSearchType::kCharalambous;
    case Algorithm::kOneStepSecant:
    case Algorithm::kBfgs: return LineSearchType::kBacktracking;
    default: return std::nullopt;
  }
}

MinimizerOptions MatlabLegacy2002Options(Algorithm algorithm) {
  MinimizerOptions options;
  options.algorithm = algorithm;
  if (algorithm == Algorithm::kConjugateGradientFletcherReeves ||
      algorithm == Algorithm::kConjugateGradientPolakRibiere ||
      algorithm == Algorithm::kConjugateGradientPowellBeale) {
    options.stopping.max_epochs = 100;
    options.stopping.min_gradient = 1e-6;
    options.stopping.max_fail = 5 + 1;  // 2002: stop when numFail > 5
    // NNT 4's srchcha: no abs() on the first-step estimate, tol only ever decreased.
    options.line_search_options.matlab_release = LineSearchOptions::MatlabRelease::kNnt4;
  }
  // NNT 4's trainlm step with the plain sums and trainbr's gamma from the epoch's start.
  options.levenberg_marquardt.release = LevenbergMarquardtRelease::kLegacy;
  return options;
}

MinimizerOptions Matlab2008Options(Algorithm algorithm) {
  MinimizerOptions options;
  options.algorithm = algorithm;
  options.levenberg_marquardt.release = LevenbergMarquardtRelease::kLegacy;
  return options;
}

bool MinimizerOptions::IsValid(std::string* error) const {
  if (!stopping.IsValid(error)) return false;
  if (initial_mu && !(*initial_mu > 0.0)) {
    if (error) *error = "initial_mu must be > 0";
    return false;
  }
  switch (algorithm) {
    case Algorithm::kGradientDescent:
    case Algorithm::kGradientDescentMomentum:
    case Algorithm::kGradientDescentAdaptive:
    case Algorithm::kGradientDescentAdaptiveMomentum: return gradient_descent.IsValid(error);
    case Algorithm::kRprop: return rprop.IsValid(error);
    case Algorithm::kConjugateGradientFletcherReeves:
    case Algorithm::kConjugateGradientPolakRibiere:
    case Algorithm::kConjugateGradientPowellBeale:
    case Algorithm::kOneStepSecant:
    case Algorithm::kBfgs: return line_search_options.IsValid(error);
    case Algorithm::kScaledConjugateGradient: return scg.IsValid(error);
    case Algorithm::kLevenbergMarquardt: {
      LevenbergMarquardtOptions lm = levenberg_marquardt;
      if (initial_mu) lm.mu = *initial_mu;
      return lm.IsValid(error);
    }
    case Algorithm::kBayesianRegularization: {
      if (!levenberg_marquardt.IsValid(error)) return false;
      const double mu = initial_mu.value_or(0.005);
      if (!(mu < levenberg_marquardt.mu_max)) {
        if (error) *error = "levenberg_marquardt.mu_max must be > the initial mu of trainbr";
        return false;
      }
      return true;
    }
    case Algorithm::kLbfgs: return lbfgs.IsValid(error);
  }
  return true;
}

TrainingSummary Minimize(DifferentiableFunction& f, const MinimizerOptions& options, Vector* x,
                         const TrainingHooks& hooks) {
  const Algorithm algorithm = options.algorithm;
  const std::string_view name = MatlabName(algorithm);
  std::string error;
  if (!options.IsValid(&error)) return EpochMonitor::Invalid(name, error);
  if (x == nullptr || x->size() != f.num_parameters()) {
    return EpochMonitor::Invalid(name, "x must have f.num_parameters() entries");
  }
  StoppingCriteria stopping = options.stopping;
  if (!stopping.min_gradient) stopping.min_gradient = DefaultMinGradient(algorithm);
  if (!stopping.max_fail) stopping.max_fail = DefaultMaxFail(algorithm);
  const LineSearchType line_search =
      options.line_search.value_or(DefaultLineSearch(algorithm).value_or(
          LineSearchType::kCharalambous));
  const LineSearchOptions& ls = options.line_search_options;
  switch (algorithm) {
    case Algorithm::kGradientDescent:
      return MinimizeGradientDescent(f, GradientDescentVariant::kPlain, options.gradient_descent,
                                     stopping, x, hooks);
    case Algorithm::kGradientDescentMomentum:
      return MinimizeGradientDescent(f, GradientDescentVariant::kMomentum,
                                     options.gradient_descent, stopping, x, hooks);
    case Algorithm::kGradientDescentAdaptive:
      return MinimizeGradientDescent(f, GradientDescentVariant::kAdaptive,
                                     options.gradient_descent, stopping, x, hooks);
    case Algorithm::kGradientDescentAdaptiveMomentum:
      return MinimizeGradientDescent(f, GradientDescentVariant::kAdaptiveMomentum,
                                     options.gradient_descent, stopping, x, hooks);
    case Algorithm::kRprop: return MinimizeRprop(f, options.rprop, stopping, x, hooks);
    case Algorithm::kConjugateGradientFletcherReeves:
      return MinimizeConjugateGradient(f, ConjugateGradientUpdate::kFletcherReeves, line_search,
                                       ls, stopping, x, hooks);
    case Algorithm::kConjugateGradientPolakRibiere:
      return MinimizeConjugateGradient(f, ConjugateGradientUpdate::kPolakRibiere, line_search,
                                       ls, stopping, x, hooks);
    case Algorithm::kConjugateGradientPowellBeale:
      return MinimizeConjugateGradient(f, ConjugateGradientUpdate::kPowellBeale, line_search, ls,
                                       stopping, x, hooks);
    case Algorithm::kScaledConjugateGradient:
      return MinimizeScaledConjugateGradient(f, options.scg, stopping, x, hooks);
    case Algorithm::kOneStepSecant:
      return MinimizeOneStepSecant(f, line_search, ls, stopping, x, hooks);
    case Algorithm::kBfgs: return MinimizeBfgs(f, line_search, ls, stopping, x, hooks);
    case Algorithm::kLbfgs: return MinimizeLbfgs(f, options.lbfgs, stopping, x, hooks);
    case Algorithm::kLevenbergMarquardt:
    case Algorithm::kBayesianRegularization: break;
  }
  auto* least_squares = dynamic_cast<LeastSquaresFunction*>(&f);
  if (least_squares == nullptr) {
    return EpochMonitor::Invalid(
        name, std::string(name) + " needs f to be a LeastSquaresFunction (J^T J and J^T r)");
  }
  if (algorithm == Algorithm::kLevenbergMarquardt) {
    LevenbergMarquardtOptions lm = options.levenberg_marquardt;
    if (options.initial_mu) lm.mu = *options.initial_mu;
    return MinimizeLevenbergMarquardt(*least_squares, lm, stopping, x, hooks);
  }
  BayesianRegularizationOptions br;
  br.mu = options.initial_mu.value_or(br.mu);
  br.mu_decrease = options.levenberg_marquardt.mu_decrease;
  br.mu_increase = options.levenberg_marquardt.mu_increase;
  br.mu_max = options.levenberg_marquardt.mu_max;
  br.release = options.levenberg_marquardt.release;
  br.use_lapack = options.levenberg_marquardt.use_lapack;
  return MinimizeBayesianRegularization(*least_squares, br, stopping, x, hooks);
}

}  // namespace propsense::train
