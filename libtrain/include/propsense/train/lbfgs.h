#pragma once
// Limited-memory BFGS (Nocedal 1980; Liu & Nocedal 1989) through NLopt's LD_LBFGS (Luksan's
// implementation). NLopt stays out of this header.
#include <string>

#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

struct LbfgsOptions {
  int history = 10;               // NLopt vector storage (number of correction pairs)
  bool IsValid(std::string* error) const;
};

inline constexpr double kLbfgsMinGradient = 1e-6;

// NLopt reports no iterates, only evaluations. An evaluation whose cost is below every earlier
// one is taken as NLopt's next iterate and counted as an epoch: the shared epoch driver records
// it, applies every stopping test (validation stopping included) and fires on_epoch; a stop
// calls NLopt's force_stop. When NLopt itself ends (its own tolerances or round-off), the run
// stops with kMinStep and the message names NLopt's result. NLopt exceptions are caught here;
// an exception thrown by f or a hook is carried through NLopt and rethrown to the caller.
// Resume (hooks.resume): NLopt's correction pairs cannot be read or set, so a resumed run
// restarts NLopt (memory and first step) from the checkpointed iterate; the epoch driver's
// state continues exactly, the trajectory after the checkpoint is not the uninterrupted one.
TrainingSummary MinimizeLbfgs(DifferentiableFunction& f, const LbfgsOptions& options,
                              const StoppingCriteria& stopping, Vector* x,
                              const TrainingHooks& hooks = {});

}  // namespace propsense::train
