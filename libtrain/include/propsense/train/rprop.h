#pragma once
// Resilient backpropagation (Riedmiller & Braun 1993): MATLAB trainrp and FANN's iRPROP-
// (Igel & Huesken 2000), with Prechelt's Proben1 (1994) presets.
#include <string>

#include "propsense/train/objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

enum class RpropVariant {
  // trainrp: Delta grows by delt_inc while the gradient sign is kept, shrinks by delt_dec when it
  // flips; every weight steps -sign(g) Delta each epoch (no weight backtracking).
  kMatlab,
  // iRPROP- (FANN's RPROP): on a sign flip Delta shrinks and the stored gradient is set to
  // zero, so that weight does not move this epoch and is not shrunk again next epoch.
  kIRpropMinus,
};

struct RpropOptions {             // trainrp defaults
  RpropVariant variant = RpropVariant::kMatlab;
  double delta_increase = 1.2;    // delt_inc (eta+)
  double delta_decrease = 0.5;    // delt_dec (eta-)
  double delta_initial = 0.07;    // delta0
  double delta_max = 50.0;        // deltamax
  double delta_min = 0.0;
  // Prechelt (Proben1 1994): Delta0 drawn uniformly per weight in [low, high] when high > 0.
  double delta_initial_random_low = 0.0;
  double delta_initial_random_high = 0.0;
  unsigned seed = 1;              // for the random Delta0 draw (std::mt19937_64)
  // kMatlab: R2012b trainrp starts with g_prev = g, so every Delta grows once before the first
  // step; false: Riedmiller & Braun's (1993) g_prev = 0, the first step is Delta0 itself (the
  // Proben1 presets: Prechelt's RPROP is theirs). iRPROP- always starts from 0.
  bool previous_gradient_starts_as_gradient = true;
  static RpropOptions Proben1Linear();  // eta+ 1.2, eta- 0.5, Delta0 in [0.005, 0.02], max 50, min 0
  static RpropOptions Proben1Mlp();     // eta+ 1.1, eta- 0.5, Delta0 in [0.05, 0.2], max 50, min 0
  bool IsValid(std::string* error) const;
};

inline constexpr double kRpropMinGradient = 1e-5;  // trainrp min_grad

// One gradient evaluation per epoch; the record's step is the largest Delta. trainrp starts with
// g_prev = g (MATLAB R2012b; previous_gradient_starts_as_gradient), so every Delta grows once
// before the first step; iRPROP- and the Proben1 presets from 0.
TrainingSummary MinimizeRprop(DifferentiableFunction& f, const RpropOptions& options,
                              const StoppingCriteria& stopping, Vector* x,
                              const TrainingHooks& hooks = {});

}  // namespace propsense::train
