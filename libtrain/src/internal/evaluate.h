#pragma once
// Counted evaluations for the trainers: the epoch monitor tallies every call, and a failed or
// non-finite evaluation comes back as false with *cost = NaN.
#include <cmath>
#include <limits>

#include "propsense/train/epoch_monitor.h"
#include "propsense/train/objective.h"

namespace propsense::train::internal {

inline bool EvaluateCostAndGradient(DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                                    EpochMonitor& monitor, double* cost, Vector* gradient) {
  monitor.CountCostEvaluations();
  monitor.CountGradientEvaluations();
  const bool ok = f.Evaluate(x, cost, gradient) && std::isfinite(*cost) &&
                  gradient->allFinite();
  if (!ok) *cost = std::numeric_limits<double>::quiet_NaN();
  monitor.NoteEvaluation(ok);
  return ok;
}

inline bool EvaluateCost(DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                         EpochMonitor& monitor, double* cost) {
  monitor.CountCostEvaluations();
  const bool ok = f.Evaluate(x, cost, nullptr) && std::isfinite(*cost);
  if (!ok) *cost = std::numeric_limits<double>::quiet_NaN();
  monitor.NoteEvaluation(ok);
  return ok;
}

// Starts the monitor at x: evaluates cost and gradient, records epoch 0. false when the run
// must not continue (non-finite start, or a stopping test already met).
inline bool StartAt(DifferentiableFunction& f, const Eigen::Ref<const Vector>& x,
                    EpochMonitor& monitor, double* cost, Vector* gradient,
                    const EpochValues& values = {}) {
  gradient->resize(x.size());
  if (!EvaluateCostAndGradient(f, x, monitor, cost, gradient)) {
    monitor.Start(x, std::numeric_limits<double>::quiet_NaN(),
                  std::numeric_limits<double>::quiet_NaN(), values);
    return false;
  }
  return monitor.Start(x, *cost, gradient->norm(), values);
}

}  // namespace propsense::train::internal
