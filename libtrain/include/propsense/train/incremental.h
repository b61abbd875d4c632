#pragma once
// Incremental (on-line, per-sample) back-propagation with learning rate and momentum, as FANN's
// FANN_TRAIN_INCREMENTAL (fann_train on each pattern; fann_update_weights):
//   delta_w = -eta * grad(1/2 sum_k e_k^2) + alpha * delta_w_previous,   w += delta_w,
// applied after every training sample. One epoch is one pass over the training samples, in a
// seeded random order (or file order). After each epoch the same record, hooks and stopping
// rules as the batch trainers apply (training.h): goal, epochs, time, min_grad on the batch
// gradient, and MATLAB validation stopping (max_fail; best-validation weights returned).
#include <cstdint>
#include <string>

#include "propsense/train/network_objective.h"
#include "propsense/train/training.h"

namespace propsense::train {

struct IncrementalOptions {
  double learning_rate = 0.7;  // FANN default learning_rate
  double momentum = 0.0;       // FANN default learning_momentum
  bool shuffle = true;         // a fresh seeded permutation every epoch; false: file order (FANN)
  std::uint64_t seed = 1;
  // min_gradient unset: 1e-5 (as MATLAB traingd); max_fail unset: 6.
  StoppingCriteria stopping;
  bool IsValid(std::string* error) const;
};

// Trains from *x (updated to the returned weights). Never throws for numerical trouble: a
// non-finite update stops with kNonFiniteCost and restores the weights of the last good epoch.
TrainingSummary TrainIncremental(NetworkObjective& objective, const IncrementalOptions& options,
                                 Vector* x, const TrainingHooks& hooks = {});

}  // namespace propsense::train
