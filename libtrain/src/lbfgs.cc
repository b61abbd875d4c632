#include "propsense/train/lbfgs.h"

#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <vector>

#include "internal/evaluate.h"
#include "internal/option_check.h"
#include "propsense/train/epoch_monitor.h"

namespace propsense::train {
namespace {

constexpr std::string_view kName = "nlopt_lbfgs";

struct CallbackContext {
  DifferentiableFunction* f = nullptr;
  EpochMonitor* monitor = nullptr;
  Vector gradient;
  double best_cost = std::numeric_limits<double>::infinity();
  // An exception from f or a hook, carried across NLopt's C code and rethrown to the caller.
  std::exception_ptr error;
};

std::string_view ResultName(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return "failure";
  }
}

// NLopt objective. An evaluation below every earlier cost is NLopt's next iterate: it goes
// through the shared epoch driver, and a stop there ends NLopt through nlopt::forced_stop.
double ObjectiveUnguarded(unsigned n, const double* x_data, double* gradient_data,
                          CallbackContext& context) {
  // NLopt's C++ wrapper turns our forced_stop into nlopt_force_stop, which its L-BFGS checks
  // only after its next call of the objective: answer that call without evaluating anything.
  if (context.monitor->stopped()) throw nlopt::forced_stop();
  const Eigen::Map<const Vector> x(x_data, static_cast<Eigen::Index>(n));
  double cost = 0.0;
  bool ok;
  if (gradient_data != nullptr) {
    ok = internal::EvaluateCostAndGradient(*context.f, x, *context.monitor, &cost,
                                           &context.gradient);
  } else {
    ok = internal::EvaluateCost(*context.f, x, *context.monitor, &cost);
  }
  if (!ok) {
    if (context.monitor->stopped()) throw nlopt::forced_stop();  // too many in a row
    // Rejected point: NLopt's line search backs off from an infinite cost.
    if (gradient_data != nullptr) {
      Eigen::Map<Vector>(gradient_data, static_cast<Eigen::Index>(n)).setZero();
    }
    return std::numeric_limits<double>::infinity();
  }
  if (gradient_data != nullptr) {
    Eigen::Map<Vector>(gradient_data, static_cast<Eigen::Index>(n)) = context.gradient;
    if (cost < context.best_cost) {
      context.best_cost = cost;
      if (!context.monitor->EndEpoch(x, cost, context.gradient.norm())) {
        throw nlopt::forced_stop();
      }
    }
  }
  return cost;
}

double Objective(unsigned n, const double* x_data, double* gradient_data, void* data) {
  auto& context = *static_cast<CallbackContext*>(data);
  try {
    return ObjectiveUnguarded(n, x_data, gradient_data, context);
  } catch (const nlopt::forced_stop&) {
    throw;
  } catch (...) {
    context.error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

}  // namespace

bool LbfgsOptions::IsValid(std::string* error) const {
  return internal::Require(history >= 1, "lbfgs.history", "must be >= 1",
                           static_cast<double>(history), error);
}

TrainingSummary MinimizeLbfgs(DifferentiableFunction& f, const LbfgsOptions& options,
                              const StoppingCriteria& stopping, Vector* x,
                              const TrainingHooks& hooks) {
  std::string error;
  if (!options.IsValid(&error) || !stopping.IsValid(&error)) {
    return EpochMonitor::Invalid(kName, error);
  }
  EpochMonitor monitor(kName, stopping, kLbfgsMinGradient, 6, hooks);
  const Eigen::Index n = x->size();
  CallbackContext context;
  context.f = &f;
  context.monitor = &monitor;
  context.gradient.resize(n);
  double cost = 0.0;
  if (hooks.resume != nullptr) {
    // NLopt's L-BFGS memory cannot be saved or restored: a resume restarts the memory (and
    // NLopt's first step) from the checkpointed iterate; the epoch driver's state (record,
    // best weights, validation failures) continues exactly.
    if (!monitor.Resume(*hooks.resume, x)) return monitor.Finish(x);
    cost = hooks.resume->record.back().cost;
  } else if (!internal::StartAt(f, *x, monitor, &cost, &context.gradient)) {
    return monitor.Finish(x);
  }
  monitor.SetStateWriter([](TrainerState*) {});  // nothing of NLopt's own can be written
  context.best_cost = cost;
  try {
    nlopt::opt optimizer(nlopt::LD_LBFGS, static_cast<unsigned>(n));
    optimizer.set_min_objective(&Objective, &context);
    optimizer.set_vector_storage(static_cast<unsigned>(options.history));
    optimizer.set_ftol_rel(0.0);
    optimizer.set_xtol_rel(0.0);
    if (std::isfinite(stopping.max_time_s)) optimizer.set_maxtime(stopping.max_time_s);
    std::vector<double> x_nlopt(x->data(), x->data() + n);
    double final_cost = 0.0;
    const nlopt::result result = optimizer.optimize(x_nlopt, final_cost);
    if (!monitor.stopped()) {
      monitor.Stop(result == nlopt::MAXTIME_REACHED ? StopReason::kMaxTime : StopReason::kMinStep,
                   "NLopt LD_LBFGS ended by itself (" + std::string(ResultName(result)) + ").");
    }
  } catch (const nlopt::forced_stop&) {
    // Our own stop from the epoch driver, or an exception from f or a hook (rethrown below).
    if (context.error) std::rethrow_exception(context.error);
    if (!monitor.stopped()) monitor.Stop(StopReason::kUserRequest);
  } catch (const nlopt::roundoff_limited&) {
    if (!monitor.stopped()) {
      monitor.Stop(StopReason::kMinStep, "NLopt LD_LBFGS: no further progress (round-off limited).");
    }
  } catch (const std::exception& e) {
    if (!monitor.stopped()) {
      monitor.Stop(StopReason::kMinStep, std::string("NLopt LD_LBFGS failed: ") + e.what());
    }
  }
  return monitor.Finish(x);
}

}  // namespace propsense::train
