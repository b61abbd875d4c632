// Epochs, evaluations and wall time of every batch trainer on the Moré–Garbow–Hillstrom test
// functions (Rosenbrock from (-1.2, 1), Wood from (-3, -1, -3, -1)) with MATLAB default
// options, printed as a Markdown table. Run: build/bench/bench_minimizers
// Each row stops at the algorithm's default min_gradient or 100000 epochs; "reached" is
// |x - x*| <= 1e-3.
#include <chrono>
#include <cstdio>
#include <vector>

#include "../tests/train/test_functions.h"
#include "propsense/train/minimizer.h"

namespace {

using propsense::train::Algorithm;
using propsense::train::MinimizerOptions;
using propsense::train::TrainingSummary;
using propsense::train::Vector;

struct Row {
  int epochs;
  int cost_evaluations;
  int gradient_evaluations;
  double error;
  double seconds;
  TrainingSummary summary;
};

template <typename Function>
Row RunOne(Algorithm algorithm, const Vector& start, const Vector& minimiser) {
  Function f;
  Vector x = start;
  MinimizerOptions options;
  options.algorithm = algorithm;
  options.stopping.max_epochs = 100000;
  options.stopping.max_fail = 0;
  // traingd/traingdm at MATLAB's lr = 0.01 diverge on both functions; 1e-3 is stable.
  if (algorithm == Algorithm::kGradientDescent || algorithm == Algorithm::kGradientDescentMomentum) {
    options.gradient_descent.learning_rate = 1e-3;
  }
  const auto start_time = std::chrono::steady_clock::now();
  TrainingSummary summary = propsense::train::Minimize(f, options, &x);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return {summary.epochs, summary.num_cost_evaluations, summary.num_gradient_evaluations,
          (x - minimiser).norm(), seconds, summary};
}

}  // namespace

int main() {
  namespace t = propsense::train::testing;
  const std::vector<Algorithm> algorithms = {
      Algorithm::kGradientDescent,   Algorithm::kGradientDescentMomentum,
      Algorithm::kGradientDescentAdaptive, Algorithm::kGradientDescentAdaptiveMomentum,
      Algorithm::kRprop,             Algorithm::kConjugateGradientFletcherReeves,
      Algorithm::kConjugateGradientPolakRibiere, Algorithm::kConjugateGradientPowellBeale,
      Algorithm::kScaledConjugateGradient, Algorithm::kOneStepSecant,
      Algorithm::kLevenbergMarquardt, Algorithm::kBayesianRegularization,
      Algorithm::kBfgs,              Algorithm::kLbfgs};
  std::printf("| algorithm | Rosenbrock epochs | cost/grad evals | |x-x*| | stop | Wood epochs | "
              "cost/grad evals | |x-x*| | stop |\n|---|---|---|---|---|---|---|---|---|\n");
  for (Algorithm algorithm : algorithms) {
    // LM/BR need the residual forms; the others minimise the same residual forms' cost
    // (1/m) sum r^2, whose minimisers are the same.
    const Row r = RunOne<t::RosenbrockResiduals>(algorithm, t::RosenbrockResiduals::Start(),
                                                 Vector::Ones(2));
    const Row w =
        RunOne<t::WoodResiduals>(algorithm, t::WoodResiduals::Start(), Vector::Ones(4));
    std::printf("| %s | %d | %d/%d | %.1e | %s | %d | %d/%d | %.1e | %s |\n",
                std::string(propsense::train::MatlabName(algorithm)).c_str(), r.epochs,
                r.cost_evaluations, r.gradient_evaluations, r.error,
                std::string(propsense::train::ToString(r.summary.stop_reason)).c_str(), w.epochs,
                w.cost_evaluations, w.gradient_evaluations, w.error,
                std::string(propsense::train::ToString(w.summary.stop_reason)).c_str());
  }
  std::printf("\ntrainbr minimises beta E_D + alpha E_W, not E_D: on these zero-residual problems "
              "from the standard starts the evidence update drives gamma -> 0 and the weights to "
              "0, so its rows do not measure reaching x*.\n");
  return 0;
}
