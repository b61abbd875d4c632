#pragma once
// The study's virtual sensors (seed eqs. 16-19, Figs. 4 and 6): static maps trained with
// libtrain on the training rows of the shipped trial data and evaluated on the held-out rows
// against the noise-free truth columns:
//   hull_resistance    R(u, Δ)            towing tank               (seed eq. 16, Fig. 4b)
//   brake_power        P_B(u, Δ)          calm-water sea trials     (Fig. 4a, eq. 17)
//   engine_torque      Q(F, n)            engine test bed           (eq. 19, Fig. 6)
//   propeller_kt/_kq   K_T, K_Q(J, P/D)   open-water tests          (eqs. 13-14)
//   wake_fraction      w(u, Δ)            sea trials, torque identity (eq. 12, Table 2)
//   thrust_deduction   t(u, Δ)            sea trials with R from the tank (Table 2)
//   displacement       Δ(u, n, P/D, P_B)  calm-water sea trials     (the seed's conclusion)
// w and t are not measured on trials: DerivePropulsionFactors computes them per trial row from
// the measured shaft torque through the trained K_Q (torque identity: J where K_Q(J, P/D)
// equals the trial's K_Q), then t = 1 - R(u, Δ) / (N T) with T from K_T at that J.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "propsense/plant/simulation/ship_config.h"
#include "propsense/train/minimizer.h"
#include "propsense/train/model.h"
#include "propsense/train/network.h"
#include "propsense/train/point_model.h"
#include "propsense/train/table.h"

namespace propsense::plant {

struct VirtualSensorSpec {
  std::string name;                       // model file stem: <models>/<name>.json
  std::string title;                      // "hull resistance R(u, Δ)"
  std::string reference;                  // "seed eq. 16, Fig. 4b"
  std::string data_file;                  // in the data folder, or kDerivedFactors
  std::vector<std::string> inputs;        // measured columns
  std::string output;                     // measured column
  std::vector<std::string> truth_inputs;  // noise-free counterparts, one per input
  std::string truth_output;
  bool calm_water_only = false;           // sea-trial rows with external_force_flag == 0
  // Hidden neurons; 0: SensorTrainingOptions::hidden_neurons. The w and t sensors get few: the
  // trials determine little more than their level and trend, under per-row noise ten times
  // their variation over the loadings.
  int hidden_neurons = 0;
};
// The data file name of the w, t sensors: rows derived from the sea trials.
inline constexpr const char* kDerivedFactors = "sea_trials.csv (torque identity)";

// The catalogue, in training order (the w, t sensors need the tank and open-water sensors).
const std::vector<VirtualSensorSpec>& StudySensorSpecs();

struct SensorTrainingOptions {
  train::Algorithm algorithm = train::Algorithm::kScaledConjugateGradient;  // as the seed
  int hidden_neurons = 10;
  int restarts = 5;           // multi-start; the best by validation error is kept
  int epochs = 5000;
  // Validation stop after this many rising checks, the best-validation weights kept. MATLAB's
  // 6 stops SCG on these smooth two-input maps long before it reaches the noise floor (towing
  // tank: test RMSE 4.2 kN at 6 against 3.2 kN at 100, LM's 3.1 kN; the study's README);
  // patience costs only epochs.
  int max_fail = 100;
  // The 1990 paper's Nguyen-Widrow weights (row norm 0.7 S^(1/R)), not MATLAB initnw's (1.4
  // S^(1/R), propsense train's default): measured on the shipped data, the quick study (one start,
  // 300 epochs) trains every sensor 2-10x better from them on each of seeds 1-8 (e.g. K_Q 0.35-0.84 %
  // against 1.65-6.4 % relative RMSE, t 0.010-0.024 against 0.018-0.064), and the full study
  // (5 starts, 5000 epochs) comes out even over seeds 1-4 (initnw better on P_B and R at full
  // load, worse on K_T and R in ballast).
  train::Initialization initialization = train::Initialization::kNguyenWidrow;
  std::uint64_t seed = 1;
  int threads = 0;            // for the restarts; 0: one per core
  bool IsValid(std::string* error) const;
};

// Errors of one sensor on its held-out rows, predicted from the truth inputs, against the truth.
struct SensorEvaluation {
  Eigen::Index test_rows = 0;
  double rmse = 0.0;            // output units
  double rmse_relative = 0.0;   // RMSE / RMS of the true output
  double max_abs_error = 0.0;
  double r_squared = 0.0;
};

struct TrainedSensor {
  VirtualSensorSpec spec;
  train::Model model;
  SensorEvaluation test;
  int epochs = 0;
  std::string stop_reason;
  double validation_perf = 0.0;  // MSE on scaled targets
  double seconds = 0.0;
};

// Rows of the w, t derivation: how many trial rows the torque identity could invert.
struct PropulsionFactorDerivation {
  Eigen::Index trial_rows = 0;      // calm-water rows offered
  Eigen::Index derived_rows = 0;    // rows with a J root inside the open-water range
  double min_ship_speed_mps = 0.0;  // rows below are dropped (trial speed noise dominates)
  double wake_bias = 0.0;           // mean(w_derived - w_true) over the derived rows
  double thrust_deduction_bias = 0.0;
  train::Table table;               // ship_speed_mps, displacement_t, wake_fraction, ... split
};

struct VirtualSensorSet {
  std::vector<TrainedSensor> sensors;
  PropulsionFactorDerivation factors;
  // Throws InputError naming an unknown sensor.
  const TrainedSensor& Get(const std::string& name) const;
};

// Progress: the sensor being trained and its index in the catalogue.
using SensorProgress = std::function<void(const std::string& name, int index, int count)>;

// Trains the catalogue on <data_dir>/*.csv. Throws InputError for a missing or malformed file
// (named) and RunError when a sensor cannot be trained (named).
VirtualSensorSet TrainStudySensors(const std::string& data_dir, const ShipConfig& ship,
                                   const SensorTrainingOptions& options,
                                   const SensorProgress& progress = {});

// One sensor of the catalogue trained on a table (the rows of its file, or the derived w, t
// rows); RunError naming the sensor when training fails.
TrainedSensor TrainSensor(const VirtualSensorSpec& spec, const train::Table& data,
                          const std::string& data_hash, const SensorTrainingOptions& options);

// Why the study trains as it does: the hull-resistance sensor trained with `options` and with
// MATLAB's defaults for SCG and LM (max_fail 6), each scored against the truth.
struct TrainerComparison {
  std::string label;        // "trainscg, max_fail 100 (the study's)"
  SensorEvaluation test;
  int epochs = 0;
};
std::vector<TrainerComparison> CompareTrainers(const std::string& data_dir,
                                               const SensorTrainingOptions& options);

// The w, t rows from calm-water sea trials (columns as in the sea_trials layout) and the
// trained tank and open-water sensors; `ship` gives D, rho, N and the shaft line.
PropulsionFactorDerivation DerivePropulsionFactors(const train::Table& sea_trials,
                                                   const ShipConfig& ship,
                                                   const train::PointModel& kt,
                                                   const train::PointModel& kq,
                                                   const train::PointModel& resistance);

// The evaluation of a model against the truth columns of the table's test rows.
SensorEvaluation EvaluateAgainstTruth(const train::Model& model, const VirtualSensorSpec& spec,
                                      const train::Table& table);

}  // namespace propsense::plant
