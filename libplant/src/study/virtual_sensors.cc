#include "propsense/plant/study/virtual_sensors.h"

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "internal/param_check.h"
#include "propsense/plant/machinery/shaft.h"
#include "propsense/plant/units.h"
#include "propsense/train/error.h"
#include "propsense/train/metrics.h"
#include "propsense/train/trainer.h"

namespace propsense::plant {
namespace {

// Trial rows below this speed are not used for w and t: the speed log's noise (0.05 m/s)
// is then more than 1 % of u, which the wake 1 - J n D / u and the thrust deduction
// 1 - R(u) / (N T) inherit several times over (measured: t scatters by 0.05 at 4 m/s).
constexpr double kMinFactorSpeed_mps = 5.0;

std::vector<Eigen::Index> CalmRows(const train::Table& trials) {
  std::vector<Eigen::Index> rows;
  const auto flag = trials.Column("external_force_flag");
  for (Eigen::Index r = 0; r < trials.num_rows(); ++r) {
    if (flag(r) == 0.0) rows.push_back(r);
  }
  return rows;
}

train::TrainOptions OptionsFor(const VirtualSensorSpec& spec, const SensorTrainingOptions& o) {
  train::TrainOptions t;
  for (const std::string& name : spec.inputs) t.inputs.push_back(train::InputSpec{name, {0}});
  t.outputs = {spec.output};
  t.division = train::ParseDivision("column:split");
  t.hidden_sizes = {spec.hidden_neurons > 0 ? spec.hidden_neurons : o.hidden_neurons};
  t.initialization = o.initialization;
  t.minimizer.algorithm = o.algorithm;
  t.minimizer.stopping.max_epochs = o.epochs;
  t.minimizer.stopping.max_fail = o.max_fail;
  t.seed = o.seed;
  t.restarts = o.restarts;
  t.threads = o.threads;
  t.data_source = spec.data_file;
  return t;
}

// Bisection for the J at which the trained K_Q equals kq_target at pitch P/D, on [0, j_max]
// where K_Q falls with J; false when the target lies outside K_Q(j_max) .. K_Q(0).
bool InvertTorqueCoefficient(const train::PointModel& kq, double pitch_ratio, double kq_target,
                             double j_max, double* advance_ratio) {
  auto f = [&](double j) {
    const double in[2] = {j, pitch_ratio};
    return kq.Evaluate1(in) - kq_target;
  };
  double lo = 0.0, hi = j_max;
  double f_lo = f(lo), f_hi = f(hi);
  if (!(f_lo >= 0.0 && f_hi <= 0.0)) return false;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = f(mid);
    if (f_mid > 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  *advance_ratio = 0.5 * (lo + hi);
  return true;
}

}  // namespace

const std::vector<VirtualSensorSpec>& StudySensorSpecs() {
  static const std::vector<VirtualSensorSpec> specs = {
      {"hull_resistance", "hull resistance R(u, Δ)", "seed eq. 16, Fig. 4b", "towing_tank.csv",
       {"ship_speed_mps", "displacement_t"}, "hull_resistance_n",
       {"true_ship_speed_mps", "displacement_t"}, "true_hull_resistance_n", false},
      {"brake_power", "brake power P_B(u, Δ)", "seed eq. 17, Fig. 4a", "sea_trials.csv",
       {"ship_speed_mps", "displacement_t"}, "brake_power_w",
       {"true_ship_speed_mps", "displacement_t"}, "true_brake_power_w", true},
      {"engine_torque", "engine load torque Q(F, n)", "seed eq. 19, Fig. 6", "engine_map.csv",
       {"fuel_flow_kgps", "engine_speed_rps"}, "brake_torque_nm",
       {"true_fuel_flow_kgps", "true_engine_speed_rps"}, "true_brake_torque_nm", false},
      {"propeller_kt", "thrust coefficient K_T(J, P/D)", "seed eq. 13", "open_water.csv",
       {"advance_ratio", "pitch_ratio"}, "kt", {"true_advance_ratio", "pitch_ratio"}, "true_kt",
       false},
      {"propeller_kq", "torque coefficient K_Q(J, P/D)", "seed eq. 14", "open_water.csv",
       {"advance_ratio", "pitch_ratio"}, "kq", {"true_advance_ratio", "pitch_ratio"}, "true_kq",
       false},
      {"displacement", "displacement Δ(u, n, P/D, P_B)", "seed, conclusions", "sea_trials.csv",
       {"ship_speed_mps", "shaft_speed_rps", "pitch_ratio", "brake_power_w"}, "displacement_t",
       {"true_ship_speed_mps", "true_shaft_speed_rps", "true_pitch_ratio", "true_brake_power_w"},
       "displacement_t", true},
      {"wake_fraction", "wake fraction w(u, Δ)", "seed eq. 12, Table 2", kDerivedFactors,
       {"ship_speed_mps", "displacement_t"}, "wake_fraction",
       {"true_ship_speed_mps", "displacement_t"}, "true_wake_fraction", false, 3},
      {"thrust_deduction", "thrust deduction t(u, Δ)", "seed Table 2", kDerivedFactors,
       {"ship_speed_mps", "displacement_t"}, "thrust_deduction",
       {"true_ship_speed_mps", "displacement_t"}, "true_thrust_deduction", false, 3},
  };
  return specs;
}

bool SensorTrainingOptions::IsValid(std::string* error) const {
  internal::ParamCheck c(error);
  c.Require(hidden_neurons >= 1 && hidden_neurons <= 200, "hidden_neurons", "must be in [1, 200]");
  c.Require(restarts >= 1 && restarts <= 64, "restarts", "must be in [1, 64]");
  c.Require(epochs >= 1 && epochs <= 100000, "epochs", "must be in [1, 100000]");
  c.Require(max_fail >= 0 && max_fail <= 1000, "max_fail", "must be in [0, 1000]");
  c.Require(threads >= 0 && threads <= 256, "threads", "must be in [0, 256]");
  return c.ok();
}

const TrainedSensor& VirtualSensorSet::Get(const std::string& name) const {
  for (const TrainedSensor& s : sensors) {
    if (s.spec.name == name) return s;
  }
  throw InputError("virtual sensors: no sensor '" + name + "'");
}

SensorEvaluation EvaluateAgainstTruth(const train::Model& model, const VirtualSensorSpec& spec,
                                      const train::Table& table) {
  const std::vector<std::string>& split = table.TextColumn("split");
  std::vector<Eigen::Index> test_rows;
  for (Eigen::Index r = 0; r < table.num_rows(); ++r) {
    if (split[static_cast<std::size_t>(r)] == "test") test_rows.push_back(r);
  }
  SensorEvaluation e;
  e.test_rows = static_cast<Eigen::Index>(test_rows.size());
  if (test_rows.empty()) {
    throw InputError(table.source() + ": no test rows to evaluate sensor '" + spec.name + "'");
  }
  const train::PointModel point(model, spec.name);
  Eigen::RowVectorXd predicted(e.test_rows), truth(e.test_rows);
  std::vector<double> in(spec.inputs.size());
  std::vector<Eigen::Ref<const Eigen::VectorXd>> columns;
  for (const std::string& name : spec.truth_inputs) columns.push_back(table.Column(name));
  const auto truth_column = table.Column(spec.truth_output);
  for (Eigen::Index i = 0; i < e.test_rows; ++i) {
    const Eigen::Index r = test_rows[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < in.size(); ++k) in[k] = columns[k](r);
    predicted(i) = point.Evaluate1(in.data());
    truth(i) = truth_column(r);
  }
  const train::RegressionMetrics m = train::ComputeRegressionMetrics(predicted, truth);
  e.rmse = m.rmse;
  e.max_abs_error = m.max_error;
  e.r_squared = m.r_squared;
  const double rms_truth = std::sqrt(truth.squaredNorm() / static_cast<double>(e.test_rows));
  e.rmse_relative = rms_truth > 0.0 ? m.rmse / rms_truth : std::nan("");
  return e;
}

PropulsionFactorDerivation DerivePropulsionFactors(const train::Table& sea_trials,
                                                   const ShipConfig& ship,
                                                   const train::PointModel& kt,
                                                   const train::PointModel& kq,
                                                   const train::PointModel& resistance) {
  const double d = ship.b_series.diameter_m;
  const double rho = ship.b_series.water_density_kgpm3;
  const int count = ship.ship_motion.propeller_count;
  const Shaft shaft(ship.shaft);
  // The open-water sensors know J only over their training range.
  const double j_max = kq.input_max(kq.InputIndex("advance_ratio"));

  PropulsionFactorDerivation out;
  out.min_ship_speed_mps = kMinFactorSpeed_mps;
  const std::vector<Eigen::Index> calm = CalmRows(sea_trials);
  out.trial_rows = static_cast<Eigen::Index>(calm.size());
  const auto u = sea_trials.Column("ship_speed_mps");
  const auto n = sea_trials.Column("shaft_speed_rps");
  const auto pitch = sea_trials.Column("pitch_ratio");
  const auto engine_torque = sea_trials.Column("engine_torque_nm");
  const auto displacement = sea_trials.Column("displacement_t");
  const auto true_u = sea_trials.Column("true_ship_speed_mps");
  const auto true_w = sea_trials.Column("true_wake_fraction");
  const auto true_t = sea_trials.Column("true_thrust_deduction");
  const std::vector<std::string>& split = sea_trials.TextColumn("split");

  std::vector<std::array<double, 7>> rows;
  std::vector<std::string> row_split;
  double wake_bias = 0.0, t_bias = 0.0;
  for (const Eigen::Index r : calm) {
    if (!(u(r) >= kMinFactorSpeed_mps) || !(n(r) > 0.0)) continue;
    // Torque identity (ITTC trial analysis): the propeller's share of the measured shaft
    // torque, Q_prop = i Q_eng - Q_f(n), as a K_Q (seed eq. 14) ...
    const double q_prop = shaft.ShaftTorque(engine_torque(r)) - shaft.FrictionTorque(n(r));
    const double kq_trial = q_prop / (rho * n(r) * n(r) * std::pow(d, 5));
    double j = 0.0;
    if (!InvertTorqueCoefficient(kq, pitch(r), kq_trial, j_max, &j)) continue;
    // ... then V_a = J n D and w = 1 - V_a / u (seed eq. 12), T from K_T (eq. 13) and
    // t = 1 - R / (N T) (Table 2) with R from the towing-tank sensor.
    const double wake = 1.0 - j * n(r) * d / u(r);
    const double kt_in[2] = {j, pitch(r)};
    const double thrust = kt.Evaluate1(kt_in) * rho * n(r) * n(r) * std::pow(d, 4);
    const double r_in[2] = {u(r), displacement(r)};
    const double hull_resistance = resistance.Evaluate1(r_in);
    if (!(thrust > 0.0)) continue;
    const double deduction = 1.0 - hull_resistance / (count * thrust);
    rows.push_back({u(r), displacement(r), wake, deduction, true_u(r), true_w(r), true_t(r)});
    row_split.push_back(split[static_cast<std::size_t>(r)]);
    wake_bias += wake - true_w(r);
    t_bias += deduction - true_t(r);
  }
  out.derived_rows = static_cast<Eigen::Index>(rows.size());
  if (rows.empty()) {
    throw RunError("wake fraction and thrust deduction: no sea-trial row could be inverted "
                   "through the open-water K_Q sensor");
  }
  out.wake_bias = wake_bias / static_cast<double>(rows.size());
  out.thrust_deduction_bias = t_bias / static_cast<double>(rows.size());
  Eigen::MatrixXd values(static_cast<Eigen::Index>(rows.size()), 7);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int c = 0; c < 7; ++c) values(static_cast<Eigen::Index>(i), c) = rows[i][static_cast<std::size_t>(c)];
  }
  out.table = train::Table({"ship_speed_mps", "displacement_t", "wake_fraction",
                            "thrust_deduction", "true_ship_speed_mps", "true_wake_fraction",
                            "true_thrust_deduction"},
                           values);
  out.table.AddTextColumn("split", row_split);
  out.table.set_source(kDerivedFactors);
  return out;
}

TrainedSensor TrainSensor(const VirtualSensorSpec& spec, const train::Table& data,
                          const std::string& data_hash, const SensorTrainingOptions& options) {
  train::TrainOptions train_options = OptionsFor(spec, options);
  train_options.data_hash = data_hash;
  const train::TrainReport report = train::TrainNetwork(data, train_options);
  if (!report.success) {
    throw RunError("virtual sensor '" + spec.name + "': training failed: " + report.message);
  }
  TrainedSensor sensor;
  sensor.spec = spec;
  sensor.model = report.model;
  sensor.test = EvaluateAgainstTruth(report.model, spec, data);
  sensor.epochs = report.best().epochs;
  sensor.stop_reason = std::string(train::ToString(report.best().stop_reason));
  sensor.validation_perf = report.best().validation_perf;
  return sensor;
}

std::vector<TrainerComparison> CompareTrainers(const std::string& data_dir,
                                               const SensorTrainingOptions& options) {
  const VirtualSensorSpec& spec = StudySensorSpecs().front();  // hull resistance, seed eq. 16
  std::string hash;
  const train::Table data = train::ReadDataCsv(
      (std::filesystem::path(data_dir) / spec.data_file).string(), {}, &hash);
  SensorTrainingOptions matlab_scg = options;
  matlab_scg.algorithm = train::Algorithm::kScaledConjugateGradient;
  matlab_scg.max_fail = 6;
  SensorTrainingOptions matlab_lm = matlab_scg;
  matlab_lm.algorithm = train::Algorithm::kLevenbergMarquardt;
  const std::vector<std::pair<std::string, SensorTrainingOptions>> runs = {
      {std::string(train::MatlabName(options.algorithm)) + ", max_fail " +
           std::to_string(options.max_fail) + " (the study's)",
       options},
      {"trainscg, max_fail 6 (MATLAB's default)", matlab_scg},
      {"trainlm, max_fail 6 (MATLAB's default trainer)", matlab_lm},
  };
  std::vector<TrainerComparison> out;
  for (const auto& [label, o] : runs) {
    const TrainedSensor s = TrainSensor(spec, data, hash, o);
    out.push_back({label, s.test, s.epochs});
  }
  return out;
}

VirtualSensorSet TrainStudySensors(const std::string& data_dir, const ShipConfig& ship,
                                   const SensorTrainingOptions& options,
                                   const SensorProgress& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("sensor training options: " + error);
  namespace fs = std::filesystem;
  VirtualSensorSet set;
  const std::vector<VirtualSensorSpec>& specs = StudySensorSpecs();
  std::vector<std::pair<std::string, train::Table>> tables;  // read once per file
  std::vector<std::string> hashes;
  tables.reserve(specs.size());  // references into it stay valid
  auto table_for = [&](const std::string& file, std::string* hash) -> const train::Table& {
    for (std::size_t i = 0; i < tables.size(); ++i) {
      if (tables[i].first == file) {
        *hash = hashes[i];
        return tables[i].second;
      }
    }
    const std::string path = (fs::path(data_dir) / file).string();
    std::string h;
    tables.emplace_back(file, train::ReadDataCsv(path, {}, &h));
    hashes.push_back(h);
    *hash = h;
    return tables.back().second;
  };
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const VirtualSensorSpec& spec = specs[k];
    if (progress) progress(spec.name, static_cast<int>(k), static_cast<int>(specs.size()));
    const auto start = std::chrono::steady_clock::now();
    train::Table data;
    std::string hash;
    if (spec.data_file == std::string(kDerivedFactors)) {
      if (set.factors.derived_rows == 0) {
        std::string trials_hash;
        const train::Table& trials = table_for("sea_trials.csv", &trials_hash);
        set.factors = DerivePropulsionFactors(
            trials, ship, train::PointModel(set.Get("propeller_kt").model, "propeller_kt"),
            train::PointModel(set.Get("propeller_kq").model, "propeller_kq"),
            train::PointModel(set.Get("hull_resistance").model, "hull_resistance"));
      }
      data = set.factors.table;
    } else {
      const train::Table& file = table_for(spec.data_file, &hash);
      data = spec.calm_water_only ? file.SelectRows(CalmRows(file)) : file;
    }
    TrainedSensor sensor = TrainSensor(spec, data, hash, options);
    sensor.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    set.sensors.push_back(std::move(sensor));
  }
  return set;
}

}  // namespace propsense::plant
