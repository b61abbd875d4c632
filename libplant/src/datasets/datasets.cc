#include "propsense/plant/datasets/datasets.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <random>
#include <sstream>

#include "internal/param_check.h"
#include "internal/staged_directory.h"
#include "internal/stream_seed.h"
#include "propsense/plant/machinery/diesel_engine.h"
#include "propsense/plant/simulation/scenario.h"
#include "propsense/plant/propulsion/sensors.h"
#include "propsense/plant/units.h"
#include "propsense/train/atomic_file.h"
#include "propsense/train/csv.h"
#include "propsense/train/error.h"
#include "propsense/version.h"

namespace propsense::plant {
namespace {

constexpr const char* kFileNames[] = {"towing_tank", "open_water", "sea_trials", "engine_map",
                                      "manoeuvres"};

// Seed of one file's noise stream: independent of every other file's.
std::uint64_t FileStreamSeed(std::uint64_t seed, std::string_view file_name) {
  return internal::NamedStreamSeed(seed, file_name);
}

// Seeded measurement noise of one file (normal deviates from SensorBank::StandardNormalPair,
// platform independent).
class NoiseStream {
 public:
  explicit NoiseStream(std::uint64_t seed) : engine_(seed) {}
  double Measure(const MeasurementNoise& noise, double true_value) {
    return true_value + noise.Sigma(true_value) * Normal();
  }
  // Standard normal deviates, both values of each Box-Muller pair in order.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double first = 0.0;
    SensorBank::StandardNormalPair(&engine_, &first, &spare_);
    has_spare_ = true;
    return first;
  }
  // Uniform in [lo, hi) from the top 53 bits of one word (platform independent).
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  // Uniform integer in [0, n) (n small; the modulo bias is below 1e-17).
  std::size_t Index(std::size_t n) { return static_cast<std::size_t>(engine_() % n); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Row-wise builder of a numeric table.
class TableBuilder {
 public:
  explicit TableBuilder(std::vector<std::string> names) : names_(std::move(names)) {}
  void Add(const std::vector<double>& row, const std::string& split) {
    if (row.size() != names_.size()) {
      throw RunError("datasets: internal error, row of " + std::to_string(row.size()) +
                     " values for " + std::to_string(names_.size()) + " columns");
    }
    values_.insert(values_.end(), row.begin(), row.end());
    splits_.push_back(split);
  }
  train::Table Build() const {
    const Eigen::Index rows = static_cast<Eigen::Index>(splits_.size());
    const Eigen::Index cols = static_cast<Eigen::Index>(names_.size());
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r) {
      for (Eigen::Index c = 0; c < cols; ++c) {
        m(r, c) = values_[static_cast<std::size_t>(r * cols + c)];
      }
    }
    train::Table table(names_, m);
    table.AddTextColumn("split", splits_);
    return table;
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> values_;
  std::vector<std::string> splits_;
};

std::vector<double> Grid(double first, double last, double step) {
  const long n = std::lround((last - first) / step);
  std::vector<double> v;
  for (long i = 0; i <= n; ++i) {
    // Rounded to 1e-9 so that 0.2 + 5 * 0.08 prints as 0.6, not 0.6000000000000001.
    v.push_back(std::round((first + static_cast<double>(i) * step) * 1e9) / 1e9);
  }
  return v;
}

bool ContainsValue(const std::vector<double>& values, double x) {
  for (double v : values) {
    if (std::abs(v - x) <= 1e-9 * std::max(1.0, std::abs(x))) return true;
  }
  return false;
}

// Holdout rule shared by the steady files (datasets.h).
std::string SplitOf(bool held_out, std::size_t index_in_line, int validation_every) {
  if (held_out) return "test";
  if (validation_every > 0 &&
      index_in_line % static_cast<std::size_t>(validation_every) == 2) {
    return "validation";
  }
  return "train";
}

std::string FormatNumber(double v) { return train::FormatDouble(v); }

std::string JoinNumbers(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s.push_back(' ');
    s.append(FormatNumber(v[i]));
  }
  return s;
}

std::string NoiseText(const MeasurementNoise& n, const char* unit) {
  std::ostringstream out;
  out << "sigma = ";
  if (n.relative > 0.0) out << FormatNumber(100.0 * n.relative) << " % of reading";
  if (n.relative > 0.0 && n.absolute > 0.0) out << " (+) ";
  if (n.absolute > 0.0) out << FormatNumber(n.absolute) << " " << unit;
  if (n.relative == 0.0 && n.absolute == 0.0) out << "0 (exact)";
  return out.str();
}

std::vector<std::string> CommonHeader(const ShipConfig& ship, const DatasetOptions& options,
                                      const std::string& file, std::uint64_t stream_seed) {
  return {" " + file + ": generated by `propsense datasets generate` (GenerateDatasets, "
                       "propsense " PROPSENSE_VERSION ")",
          " ship: " + (options.ship_label.empty() ? ship.name : options.ship_label) + " (" +
              ship.name + "); seed " + std::to_string(options.seed) + ", noise stream seed " +
              std::to_string(stream_seed),
          " synthetic data of the propsense true ship, not measurements of a real ship; "
          "true_* columns are noise-free truth for evaluation only (see datasets/README.md)"};
}

// Magnitudes below this are physically zero in every logged unit (N, W, kg/s, rev/s, ...).
constexpr double kFlushToZero = 1e-12;

void RoundToDigits(train::Table* table, int digits) {
  if (digits <= 0) return;
  for (const std::string& name : table->numeric_column_names()) {
    Eigen::Ref<Eigen::VectorXd> col = table->MutableColumn(name);
    for (Eigen::Index i = 0; i < col.size(); ++i) {
      const double v = col[i];
      if (!std::isfinite(v)) continue;
      // Decayed transients (e.g. engine torque 1e-138 N m after a fuel cut) are written as 0.
      if (std::abs(v) < kFlushToZero) {
        col[i] = 0.0;
        continue;
      }
      const int exponent = static_cast<int>(std::floor(std::log10(std::abs(v))));
      const double scale = std::pow(10.0, digits - 1 - exponent);
      col[i] = std::round(v * scale) / scale;
    }
  }
}

// ---- towing tank ---------------------------------------------------------------------------

train::Table TowingTank(const Ship& ship, const ShipConfig& config,
                        const DatasetOptions& options, std::uint64_t stream_seed) {
  const TowingTankOptions& o = options.towing_tank;
  NoiseStream noise(stream_seed);
  TableBuilder b({"displacement_t", "ship_speed_mps", "hull_resistance_n",
                  "true_ship_speed_mps", "true_hull_resistance_n"});
  for (double delta : options.displacements_t) {
    const bool held_out = ContainsValue(options.test_displacements_t, delta);
    for (std::size_t i = 0; i < o.speeds_mps.size(); ++i) {
      const double u = o.speeds_mps[i];
      const double r = ship.resistance->Resistance(u, delta);
      const double u_m = noise.Measure(o.speed, u);
      const double r_m = noise.Measure(o.resistance, r);
      b.Add({delta, u_m, r_m, u, r}, SplitOf(held_out, i, options.validation_every));
    }
  }
  train::Table t = b.Build();
  t.comments() = CommonHeader(config, options, "towing_tank.csv", stream_seed);
  t.comments().push_back(
      " steady calm-water resistance R(u, displacement) of the hull model of the ship file "
      "(Holtrop & Mennen 1982/84), full-scale values");
  t.comments().push_back(" noise: ship_speed_mps " + NoiseText(o.speed, "m/s") +
                         "; hull_resistance_n " + NoiseText(o.resistance, "N"));
  t.comments().push_back(" split: test = displacements " +
                         JoinNumbers(options.test_displacements_t) +
                         " t; validation = every " + std::to_string(options.validation_every) +
                         "th speed (offset 2) of the others; train = the rest");
  return t;
}

// ---- open water ----------------------------------------------------------------------------

train::Table OpenWater(const Ship& ship, const ShipConfig& config,
                       const DatasetOptions& options, std::uint64_t stream_seed) {
  const OpenWaterOptions& o = options.open_water;
  NoiseStream noise(stream_seed);
  // The open-water test measures the model-scale series (no ITTC-78 correction, no eta_R).
  const PropellerModel& propeller = *ship.model_propeller;
  const double d = propeller.diameter_m();
  const double rho = config.hull.water_density_kgpm3;
  TableBuilder b({"pitch_ratio", "advance_ratio", "kt", "kq", "eta0", "true_advance_ratio",
                  "true_kt", "true_kq", "true_eta0"});
  for (double pitch : o.pitch_ratios) {
    const bool held_out = ContainsValue(o.test_pitch_ratios, pitch);
    for (std::size_t i = 0;; ++i) {
      const double j = static_cast<double>(i) * o.advance_ratio_step;
      // Any rate gives the coefficients; n = 1 rev/s, V_a = J n D.
      const PropellerForces f = propeller.Evaluate(1.0, j * d, pitch);
      const double kt = f.thrust_n / (rho * std::pow(d, 4));  // seed eq. 13 with n = 1
      const double kq = f.torque_nm / (rho * std::pow(d, 5));  // seed eq. 14 with n = 1
      if (kt <= 0.0 || j > 3.0) break;  // the test ends where thrust vanishes
      // Open-water efficiency eta0 = J K_T / (2 pi K_Q) (seed Table 2, eta_0).
      const double eta0 = j * kt / (2.0 * kPi * kq);
      const double j_m = noise.Measure(o.advance_ratio, j);
      const double kt_m = noise.Measure(o.kt, kt);
      const double kq_m = noise.Measure(o.kq, kq);
      const double eta0_m = j_m * kt_m / (2.0 * kPi * kq_m);
      b.Add({pitch, j_m, kt_m, kq_m, eta0_m, j, kt, kq, eta0},
            SplitOf(held_out, i, options.validation_every));
    }
  }
  train::Table t = b.Build();
  t.comments() = CommonHeader(config, options, "open_water.csv", stream_seed);
  t.comments().push_back(
      " open-water tests of the propeller model of the ship file (Wageningen B-series, "
      "Oosterveld & van Oossanen 1975); J from 0 in steps of " +
      FormatNumber(o.advance_ratio_step) + " while K_T > 0; eta0 = J K_T / (2 pi K_Q) of the "
      "measured values");
  t.comments().push_back(" noise: advance_ratio " + NoiseText(o.advance_ratio, "") + "; kt " +
                         NoiseText(o.kt, "") + "; kq " + NoiseText(o.kq, "") +
                         "; pitch_ratio exact (set on the model)");
  t.comments().push_back(" split: test = pitch ratios " + JoinNumbers(o.test_pitch_ratios) +
                         "; validation = every " + std::to_string(options.validation_every) +
                         "th J (offset 2) of the others; train = the rest");
  return t;
}

// ---- sea trials ----------------------------------------------------------------------------

train::Table SeaTrials(const Ship& ship, const ShipConfig& config, const DatasetOptions& options,
                       std::uint64_t stream_seed, std::vector<std::string>* notes) {
  const SeaTrialOptions& o = options.sea_trials;
  NoiseStream noise(stream_seed);
  const PropulsionPlant& plant = ship.plant;
  const double lines = plant.propeller_count();
  const double gear = plant.shaft().parameters().gear_ratio;
  TableBuilder b({"run", "displacement_t", "handle", "ship_speed_mps", "shaft_speed_rps",
                  "pitch_ratio", "fuel_index", "fuel_flow_kgps", "brake_power_w",
                  "engine_brake_power_w", "mean_effective_pressure_pa", "engine_torque_nm",
                  "engine_speed_rps", "hull_resistance_n", "total_efficiency",
                  "external_force_flag", "true_ship_speed_mps", "true_shaft_speed_rps",
                  "true_pitch_ratio", "true_fuel_index", "true_fuel_flow_kgps",
                  "true_brake_power_w", "true_engine_brake_power_w",
                  "true_mean_effective_pressure_pa", "true_engine_torque_nm",
                  "true_hull_resistance_n", "true_calm_water_resistance_n",
                  "true_external_force_n", "true_total_efficiency", "true_wake_fraction",
                  "true_thrust_deduction", "true_advance_ratio", "true_propeller_thrust_n"});
  int run = 0;
  int skipped = 0;
  for (double delta : options.displacements_t) {
    const bool held_out = ContainsValue(options.test_displacements_t, delta);
    // Which handles are repeated in weather at this displacement.
    std::vector<std::size_t> order(o.handles.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const std::size_t weather =
        std::min(order.size(), static_cast<std::size_t>(o.weather_points_per_displacement));
    for (std::size_t i = 0; i < weather; ++i) {  // partial Fisher-Yates shuffle
      std::swap(order[i], order[i + noise.Index(order.size() - i)]);
    }
    std::vector<bool> in_weather(o.handles.size(), false);
    for (std::size_t i = 0; i < weather; ++i) in_weather[order[i]] = true;
    std::vector<double> fractions(o.handles.size(), 0.0);
    for (std::size_t i = 0; i < o.handles.size(); ++i) {
      if (in_weather[i]) {
        fractions[i] =
            noise.Uniform(o.min_added_resistance_fraction, o.max_added_resistance_fraction);
      }
    }

    std::size_t index_in_line = 0;
    for (std::size_t h = 0; h < o.handles.size(); ++h) {
      const Setpoints setpoints = ship.combinator.FromHandle(o.mode, o.handles[h]);
      const SteadyState calm = SteadyStateAtSetpoints(ship, config, setpoints, delta);
      const double calm_speed = calm.point.outputs.ship_speed_mps;
      for (int pass = 0; pass < 2; ++pass) {
        if (pass == 1 && !in_weather[h]) break;
        const double t_ext =
            pass == 0 ? 0.0 : -fractions[h] * ship.resistance->Resistance(calm_speed, delta);
        const SteadyState s =
            pass == 0 ? calm
                      : SteadyStateAtSetpoints(ship, config, setpoints, delta, t_ext);
        if (!s.within_envelope || !(s.point.outputs.ship_speed_mps > 0.0)) {
          ++skipped;
          continue;
        }
        const PlantOutputs& x = s.point.outputs;
        // Resistance the trial implies: the thrust the hull absorbs, N (1 - t) T = R - T_ext.
        const double implied_r = x.hull_resistance_n - t_ext;
        // Seed eq. 17: P_B eta_T = (R + T_ext) u (force magnitudes), so eta_T = R_implied u / P_B.
        const double eta_t = implied_r * x.ship_speed_mps / x.total_brake_power_w;
        const double u_m = noise.Measure(o.ship_speed, x.ship_speed_mps);
        const double n_m = noise.Measure(o.shaft_speed, x.shaft_speed_rps);
        const double p_m = noise.Measure(o.pitch_ratio, x.pitch_ratio);
        const double y_m = noise.Measure(o.fuel_index, x.fuel_index);
        const double f_m = noise.Measure(o.fuel_flow, x.total_fuel_flow_kgps);
        const double q_m = noise.Measure(o.shaft_torque, x.engine_torque_nm);
        const double mep_m = noise.Measure(o.mean_effective_pressure, x.mean_effective_pressure_pa);
        const double r_m = noise.Measure(o.hull_resistance, implied_r);
        const double n_eng_m = gear * n_m;
        const double pb_engine_m = 2.0 * kPi * n_eng_m * q_m;  // P_B = 2 pi n Q
        const double pb_m = lines * pb_engine_m;
        const double eta_m = r_m * u_m / pb_m;
        ++run;
        b.Add({static_cast<double>(run), delta, o.handles[h], u_m, n_m, p_m, y_m, f_m, pb_m,
               pb_engine_m, mep_m, q_m, n_eng_m, r_m, eta_m, pass == 1 ? 1.0 : 0.0,
               x.ship_speed_mps, x.shaft_speed_rps, x.pitch_ratio, x.fuel_index,
               x.total_fuel_flow_kgps, x.total_brake_power_w, x.brake_power_w,
               x.mean_effective_pressure_pa, x.engine_torque_nm, implied_r, x.hull_resistance_n,
               t_ext, eta_t, x.wake_fraction, x.thrust_deduction, x.advance_ratio,
               x.propeller_thrust_n},
              SplitOf(held_out, index_in_line, options.validation_every));
        ++index_in_line;
      }
    }
  }
  if (skipped > 0) {
    notes->push_back("sea_trials.csv: " + std::to_string(skipped) +
                     " trial points outside the engine envelope (torque limit or fuel-index "
                     "limits) were not run");
  }
  train::Table t = b.Build();
  t.comments() = CommonHeader(config, options, "sea_trials.csv", stream_seed);
  t.comments().push_back(
      " steady sea trials: " + std::string(ToString(o.mode)) +
      " combinator curve at handles " + JoinNumbers(o.handles) +
      "; steady state of the plant (shaft speed and pitch at their set points, thrust balance "
      "N (1 - t) T = R - T_ext); external_force_flag = 1 rows repeat a handle with an adverse "
      "T_ext = -f R(u0), f in [" +
      FormatNumber(o.min_added_resistance_fraction) + ", " +
      FormatNumber(o.max_added_resistance_fraction) + ")");
  t.comments().push_back(
      " brake_power_w, fuel_flow_kgps: total of the " + std::to_string(plant.propeller_count()) +
      " identical engines; engine_* and mean_effective_pressure_pa: per engine; "
      "hull_resistance_n: resistance the trial implies (R - T_ext); total_efficiency = "
      "hull_resistance_n ship_speed_mps / brake_power_w (seed eq. 17)");
  t.comments().push_back(
      " noise: ship speed " + NoiseText(o.ship_speed, "m/s") + "; shaft speed " +
      NoiseText(o.shaft_speed, "rev/s") + "; pitch " + NoiseText(o.pitch_ratio, "") +
      "; fuel index " + NoiseText(o.fuel_index, "") + "; fuel flow " +
      NoiseText(o.fuel_flow, "kg/s") + "; shaft torque " + NoiseText(o.shaft_torque, "N m") +
      " (brake power = 2 pi n Q of the measured values); mep " +
      NoiseText(o.mean_effective_pressure, "Pa") + "; hull resistance " +
      NoiseText(o.hull_resistance, "N"));
  t.comments().push_back(" split: test = displacements " +
                         JoinNumbers(options.test_displacements_t) +
                         " t; validation = every " + std::to_string(options.validation_every) +
                         "th run (offset 2) of each other displacement; train = the rest");
  return t;
}

// ---- engine map ----------------------------------------------------------------------------

train::Table EngineMap(const ShipConfig& config, const DatasetOptions& options,
                       std::uint64_t stream_seed) {
  const EngineMapOptions& o = options.engine_map;
  NoiseStream noise(stream_seed);
  const DieselEngine engine(config.engine);
  TableBuilder b({"engine_speed_rps", "fuel_flow_kgps", "brake_torque_nm", "brake_power_w",
                  "mean_effective_pressure_pa", "fuel_index", "load_fraction",
                  "true_engine_speed_rps", "true_fuel_flow_kgps", "true_brake_torque_nm",
                  "true_brake_power_w", "true_mean_effective_pressure_pa", "true_fuel_index"});
  for (double sf : o.speed_fractions) {
    const bool held_out = ContainsValue(o.test_speed_fractions, sf);
    const double n = sf * config.engine.rated_speed_rps;
    const double limit = engine.TorqueLimit(n);
    for (std::size_t i = 0; i < o.load_fractions.size(); ++i) {
      const double q = o.load_fractions[i] * limit;
      const double pb = engine.BrakePower(q, n);
      const double fuel = engine.FuelFlow(pb, n, 0.0);
      const double mep = engine.MeanEffectivePressure(pb, n);
      // Seed eq. 8 at steady state: Q = K_y Y.
      const double y = q / engine.torque_gain_nm();
      const double n_m = noise.Measure(o.engine_speed, n);
      const double q_m = noise.Measure(o.brake_torque, q);
      const double f_m = noise.Measure(o.fuel_flow, fuel);
      const double mep_m = noise.Measure(o.mean_effective_pressure, mep);
      const double pb_m = 2.0 * kPi * n_m * q_m;  // seed eq. 19: P_B = Q n (n in rad/s)
      b.Add({n_m, f_m, q_m, pb_m, mep_m, y, o.load_fractions[i], n, fuel, q, pb, mep, y},
            SplitOf(held_out, i, options.validation_every));
    }
  }
  train::Table t = b.Build();
  t.comments() = CommonHeader(config, options, "engine_map.csv", stream_seed);
  t.comments().push_back(
      " engine test bed, one engine: brake torque against fuel flow and engine speed over the "
      "load diagram (seed eq. 19); engine model of the ship file (torque-limit curve, SFOC of "
      "the Fourth IMO GHG Study 2020, Annex B.2, eq. 10; mep from seed eq. 18)");
  t.comments().push_back(" speed lines (fraction of rated speed) " +
                         JoinNumbers(o.speed_fractions) + "; load_fraction = torque / torque "
                         "limit at that speed, " + JoinNumbers(o.load_fractions));
  t.comments().push_back(
      " noise: engine speed " + NoiseText(o.engine_speed, "rev/s") + "; brake torque " +
      NoiseText(o.brake_torque, "N m") + "; fuel flow " + NoiseText(o.fuel_flow, "kg/s") +
      "; mep " + NoiseText(o.mean_effective_pressure, "Pa") +
      "; brake power = 2 pi n Q of the measured values; fuel index and load fraction exact "
      "(set points)");
  t.comments().push_back(" split: test = speed lines " + JoinNumbers(o.test_speed_fractions) +
                         "; validation = every " + std::to_string(options.validation_every) +
                         "th load (offset 2) of the others; train = the rest");
  return t;
}

// ---- manoeuvres ----------------------------------------------------------------------------

train::Table Manoeuvre(const ShipConfig& config, const DatasetOptions& options,
                       const ManoeuvreSpec& spec, const std::string& file,
                       std::uint64_t stream_seed) {
  const ManoeuvreOptions& o = options.manoeuvres;
  Scenario scenario;
  scenario.name = spec.name;
  scenario.description = "datasets manoeuvre " + spec.name;
  scenario.source_file = file;
  scenario.mode = spec.mode;
  scenario.command = spec.speed_demand_mps;
  scenario.displacement_t = spec.displacement_t;
  scenario.external_force_n = TimeProfile{0.0, {}};
  scenario.seed = stream_seed;
  scenario.duration_s = o.duration_s;
  scenario.step_s = o.step_s;
  scenario.log_period_s = o.log_period_s;
  SimulationOptions sim;
  sim.seed = stream_seed;
  SimulationReport report = Simulate(config, scenario, sim);
  train::Table t = std::move(report.log);
  RoundToDigits(&t, o.significant_digits);
  t.AddTextColumn("split", std::vector<std::string>(static_cast<std::size_t>(t.num_rows()),
                                                     spec.split));
  t.comments() = CommonHeader(config, options, file, stream_seed);
  std::ostringstream profile;
  profile << " manoeuvre " << spec.name << ": " << ToString(spec.mode) << " mode, "
          << FormatNumber(spec.displacement_t) << " t, speed demand from "
          << FormatNumber(spec.speed_demand_mps.initial_value) << " m/s";
  for (const ProfileEvent& e : spec.speed_demand_mps.events) {
    profile << (e.ramp_s > 0.0 ? "; ramp at " : "; step at ") << FormatNumber(e.time_s) << " s to "
            << FormatNumber(e.value) << " m/s";
    if (e.ramp_s > 0.0) profile << " over " << FormatNumber(e.ramp_s) << " s";
  }
  t.comments().push_back(profile.str());
  t.comments().push_back(
      " simulated by Simulate (RK4, step " + FormatNumber(o.step_s) + " s), logged every " +
      FormatNumber(o.log_period_s) + " s, values rounded to " +
      std::to_string(o.significant_digits) +
      " significant digits (|value| < 1e-12 written as 0); meas_* = measured channels (sensor noise of the ship file), true_* "
      "and state_* = truth, the other columns are controller signals and true plant outputs");
  t.comments().push_back(" split: the whole series is " + spec.split);
  return t;
}

void ValidateNoise(internal::ParamCheck* c, const std::string& name, const MeasurementNoise& n) {
  std::string error;
  if (!n.IsValid(&error)) c->Require(false, name + "." + error.substr(0, error.find(':')),
                                     error.substr(error.find(':') + 2));
}

}  // namespace

double MeasurementNoise::Sigma(double value) const {
  return std::hypot(relative * value, absolute);
}

bool MeasurementNoise::IsValid(std::string* error) const {
  internal::ParamCheck c(error);
  c.NonNegative("relative", relative);
  c.NonNegative("absolute", absolute);
  return c.ok();
}

const char* ToString(DatasetFile file) { return kFileNames[static_cast<int>(file)]; }

bool FromString(std::string_view text, DatasetFile* file) {
  for (int i = 0; i < 5; ++i) {
    if (text == kFileNames[i]) {
      *file = static_cast<DatasetFile>(i);
      return true;
    }
  }
  return false;
}

DatasetOptions::DatasetOptions() {
  displacements_t = Grid(16500.0, 23500.0, 500.0);
  test_displacements_t = {18000.0, 21500.0};
  towing_tank.speeds_mps = Grid(1.0, 7.0, 0.5);
  for (double u : Grid(7.25, 11.0, 0.25)) towing_tank.speeds_mps.push_back(u);
  open_water.pitch_ratios = Grid(0.5, 1.4, 0.1);
  open_water.test_pitch_ratios = {0.8, 1.2};
  sea_trials.handles = Grid(0.1, 1.0, 0.075);
  engine_map.speed_fractions = Grid(0.4, 1.0, 0.075);
  engine_map.speed_fractions.push_back(1.04);
  engine_map.load_fractions = Grid(0.1, 1.0, 0.1);
  engine_map.test_speed_fractions = {0.625, 0.85};
  const struct {
    double displacement_t;
    const char* split;
  } loads[] = {{16500.0, "train"}, {18000.0, "validation"}, {20000.0, "train"},
               {21500.0, "validation"}, {23500.0, "train"}};
  for (const auto& load : loads) {
    const std::string tag = std::to_string(static_cast<int>(load.displacement_t)) + "t";
    ManoeuvreSpec step;
    step.name = "step_" + tag;
    step.mode = CombinatorMode::kEfficiency;
    step.displacement_t = load.displacement_t;
    step.speed_demand_mps = TimeProfile{6.0, {{30.0, 9.0, 0.0}, {450.0, 7.0, 0.0}}};
    step.split = load.split;
    ManoeuvreSpec ramp;
    ramp.name = "ramp_" + tag;
    ramp.mode = CombinatorMode::kSetSpeed;
    ramp.displacement_t = load.displacement_t;
    ramp.speed_demand_mps = TimeProfile{4.0, {{30.0, 9.0, 240.0}, {450.0, 6.0, 180.0}}};
    ramp.split = load.split;
    manoeuvres.trials.push_back(step);
    manoeuvres.trials.push_back(ramp);
  }
}

bool DatasetOptions::IsValid(std::string* error) const {
  internal::ParamCheck c(error);
  c.Require(!out_dir.empty(), "out_dir", "missing (the folder to write into)");
  c.Require(!files.empty(), "files", "empty (nothing to generate)");
  c.Require(!displacements_t.empty(), "displacements_t", "empty");
  for (double d : displacements_t) c.Positive("displacements_t", d);
  c.Require(validation_every >= 0 && validation_every != 1 && validation_every != 2,
            "validation_every", "must be 0 (no validation rows) or >= 3");
  c.Require(!towing_tank.speeds_mps.empty(), "towing_tank.speeds_mps", "empty");
  for (double u : towing_tank.speeds_mps) c.Positive("towing_tank.speeds_mps", u);
  ValidateNoise(&c, "towing_tank.speed", towing_tank.speed);
  ValidateNoise(&c, "towing_tank.resistance", towing_tank.resistance);
  c.Require(!open_water.pitch_ratios.empty(), "open_water.pitch_ratios", "empty");
  for (double p : open_water.pitch_ratios) c.Positive("open_water.pitch_ratios", p);
  c.Positive("open_water.advance_ratio_step", open_water.advance_ratio_step);
  ValidateNoise(&c, "open_water.advance_ratio", open_water.advance_ratio);
  ValidateNoise(&c, "open_water.kt", open_water.kt);
  ValidateNoise(&c, "open_water.kq", open_water.kq);
  c.Require(!CommandIsSpeedDemand(sea_trials.mode), "sea_trials.mode",
            "must be a handle mode (manoeuvring or economy)");
  c.Require(!sea_trials.handles.empty(), "sea_trials.handles", "empty");
  for (double h : sea_trials.handles) c.InRange("sea_trials.handles", h, 0.0, 1.0);
  c.Require(sea_trials.weather_points_per_displacement >= 0,
            "sea_trials.weather_points_per_displacement", "must be >= 0");
  c.InRange("sea_trials.min_added_resistance_fraction", sea_trials.min_added_resistance_fraction,
            0.0, 1.0);
  c.InRange("sea_trials.max_added_resistance_fraction", sea_trials.max_added_resistance_fraction,
            sea_trials.min_added_resistance_fraction, 1.0);
  for (const auto& [name, noise] :
       {std::pair<const char*, MeasurementNoise>{"ship_speed", sea_trials.ship_speed},
        {"shaft_speed", sea_trials.shaft_speed}, {"pitch_ratio", sea_trials.pitch_ratio},
        {"fuel_index", sea_trials.fuel_index}, {"fuel_flow", sea_trials.fuel_flow},
        {"shaft_torque", sea_trials.shaft_torque},
        {"mean_effective_pressure", sea_trials.mean_effective_pressure},
        {"hull_resistance", sea_trials.hull_resistance}}) {
    ValidateNoise(&c, std::string("sea_trials.") + name, noise);
  }
  c.Require(!engine_map.speed_fractions.empty(), "engine_map.speed_fractions", "empty");
  for (double s : engine_map.speed_fractions) c.Positive("engine_map.speed_fractions", s);
  c.Require(!engine_map.load_fractions.empty(), "engine_map.load_fractions", "empty");
  for (double l : engine_map.load_fractions) c.InRange("engine_map.load_fractions", l, 0.0, 1.0);
  ValidateNoise(&c, "engine_map.engine_speed", engine_map.engine_speed);
  ValidateNoise(&c, "engine_map.brake_torque", engine_map.brake_torque);
  ValidateNoise(&c, "engine_map.fuel_flow", engine_map.fuel_flow);
  ValidateNoise(&c, "engine_map.mean_effective_pressure", engine_map.mean_effective_pressure);
  c.Positive("manoeuvres.duration_s", manoeuvres.duration_s);
  c.Positive("manoeuvres.step_s", manoeuvres.step_s);
  c.Positive("manoeuvres.log_period_s", manoeuvres.log_period_s);
  c.Require(manoeuvres.significant_digits >= 0 && manoeuvres.significant_digits <= 17,
            "manoeuvres.significant_digits", "must be in [0, 17] (0 = no rounding)");
  for (std::size_t i = 0; i < manoeuvres.trials.size(); ++i) {
    const ManoeuvreSpec& m = manoeuvres.trials[i];
    const std::string key = "manoeuvres.trials[" + std::to_string(i) + "]";
    c.Require(!m.name.empty() && m.name.find('/') == std::string::npos, key + ".name",
              "must be a non-empty file stem");
    c.Require(CommandIsSpeedDemand(m.mode), key + ".mode",
              "must be a speed-demand mode (set_speed or efficiency)");
    c.Require(m.split == "train" || m.split == "validation" || m.split == "test",
              key + ".split", "must be train, validation or test");
    std::string profile_error;
    c.Require(m.speed_demand_mps.IsValid(&profile_error), key + ".speed_demand_mps",
              profile_error);
  }
  return c.ok();
}

long DatasetReport::total_bytes() const {
  long total = 0;
  for (const GeneratedFile& f : files) total += f.bytes;
  return total;
}

std::string DatasetReport::ToText() const {
  std::ostringstream out;
  out << "datasets of " << ship_name << " (seed " << seed << "): " << files.size()
      << " files, " << total_bytes() << " bytes, " << std::setprecision(3) << wall_s
      << " s\n";
  for (const GeneratedFile& f : files) {
    out << "  " << std::left << std::setw(34) << f.name << std::right << std::setw(6) << f.rows
        << " rows " << std::setw(3) << f.columns << " columns " << std::setw(9) << f.bytes
        << " bytes  " << f.path << "\n";
  }
  for (const std::string& n : notes) out << "  note: " << n << "\n";
  return out.str();
}

DatasetReport GenerateDatasets(const ShipConfig& ship_config, const DatasetOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("datasets: " + error);
  const auto wall_start = std::chrono::steady_clock::now();
  const std::unique_ptr<Ship> ship = BuildShip(ship_config);
  for (double d : options.displacements_t) {
    if (d < ship_config.hull.min_displacement_t() - 1e-9 ||
        d > ship_config.hull.max_displacement_t() + 1e-9) {
      throw InputError("datasets: displacements_t: " + FormatNumber(d) +
                       " t is outside the ship's loading conditions [" +
                       FormatNumber(ship_config.hull.min_displacement_t()) + ", " +
                       FormatNumber(ship_config.hull.max_displacement_t()) + "] t");
    }
  }
  const bool manoeuvres_asked = std::find(options.files.begin(), options.files.end(),
                                          DatasetFile::kManoeuvres) != options.files.end();
  for (std::size_t i = 0; manoeuvres_asked && i < options.manoeuvres.trials.size(); ++i) {
    const double d = options.manoeuvres.trials[i].displacement_t;
    if (!(d >= ship_config.hull.min_displacement_t() - 1e-9 &&
          d <= ship_config.hull.max_displacement_t() + 1e-9)) {
      throw InputError("datasets: manoeuvres.trials[" + std::to_string(i) + "].displacement_t: " +
                       FormatNumber(d) + " t is outside the ship's loading conditions [" +
                       FormatNumber(ship_config.hull.min_displacement_t()) + ", " +
                       FormatNumber(ship_config.hull.max_displacement_t()) + "] t");
    }
  }
  DatasetReport report;
  report.ship_name = ship_config.name;
  report.seed = options.seed;
  // out_dir is replaced as a whole: every file is written into a sibling staging folder and read
  // back by the CSV reader, the entries of the old folder not generated here (the ship file,
  // READMEs, ...) are carried over, and the folders are swapped at the end. Any error before the
  // swap (and SIGINT/SIGTERM) leaves the old folder as it was and removes the staging folder.
  internal::StagedDirectory staged(options.out_dir);
  const std::filesystem::path dir = staged.target();

  auto emit = [&](const std::string& name, std::uint64_t stream_seed, train::Table table) {
    GeneratedFile f;
    f.name = name;
    f.path = (dir / name).string();
    f.stream_seed = stream_seed;
    f.rows = static_cast<long>(table.num_rows());
    f.columns = static_cast<long>(table.column_names().size());
    const std::string text = train::FormatCsv(table);
    f.bytes = static_cast<long>(text.size());
    staged.WriteFile(name, text);
    f.table = std::move(table);
    report.files.push_back(std::move(f));
  };
  auto has = [&](DatasetFile file) {
    return std::find(options.files.begin(), options.files.end(), file) != options.files.end();
  };
  if (has(DatasetFile::kTowingTank)) {
    const std::uint64_t s = FileStreamSeed(options.seed, "towing_tank.csv");
    emit("towing_tank.csv", s, TowingTank(*ship, ship_config, options, s));
  }
  if (has(DatasetFile::kOpenWater)) {
    const std::uint64_t s = FileStreamSeed(options.seed, "open_water.csv");
    emit("open_water.csv", s, OpenWater(*ship, ship_config, options, s));
  }
  if (has(DatasetFile::kSeaTrials)) {
    const std::uint64_t s = FileStreamSeed(options.seed, "sea_trials.csv");
    emit("sea_trials.csv", s, SeaTrials(*ship, ship_config, options, s, &report.notes));
  }
  if (has(DatasetFile::kEngineMap)) {
    const std::uint64_t s = FileStreamSeed(options.seed, "engine_map.csv");
    emit("engine_map.csv", s, EngineMap(ship_config, options, s));
  }
  if (has(DatasetFile::kManoeuvres)) {
    for (const ManoeuvreSpec& spec : options.manoeuvres.trials) {
      const std::string name = "manoeuvres/" + spec.name + ".csv";
      const std::uint64_t s = FileStreamSeed(options.seed, name);
      emit(name, s, Manoeuvre(ship_config, options, spec, name, s));
    }
  }
  // What was written is what the readers will see: each staged file loads with the project's own
  // CSV reader, with the rows and columns generated.
  for (const GeneratedFile& f : report.files) {
    const std::string staged_path = (staged.staging() / f.name).string();
    train::Table back;
    try {
      back = train::ReadCsv(staged_path);
    } catch (const std::exception& e) {
      throw RunError("datasets: " + f.path + " would not load back: " + e.what());
    }
    if (back.num_rows() != f.rows || static_cast<long>(back.column_names().size()) != f.columns) {
      throw RunError("datasets: " + f.path + " loads back with " + std::to_string(back.num_rows()) +
                     " rows and " + std::to_string(back.column_names().size()) +
                     " columns, written " + std::to_string(f.rows) + " and " +
                     std::to_string(f.columns));
    }
  }
  staged.KeepOthers();
  staged.Commit();
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start)
                      .count();
  return report;
}

// ---- describe ----------------------------------------------------------------------------------

std::string UnitOfColumn(const std::string& name) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_per_s", "1/s"},   {"_nm_per_rps", "N m s"}, {"_rps2", "rev/s^2"}, {"_mps2", "m/s^2"},
      {"_mps", "m/s"},     {"_rps", "rev/s"},        {"_rpm", "rev/min"},  {"_kgps", "kg/s"},
      {"_kgpm3", "kg/m^3"}, {"_m2ps", "m^2/s"},      {"_nm", "N m"},       {"_kgm2", "kg m^2"},
      {"_m2", "m^2"},      {"_pa", "Pa"},            {"_kw", "kW"},        {"_w", "W"},
      {"_kn", "kn"},       {"_n", "N"},              {"_t", "t"},          {"_s", "s"},
      {"_m", "m"},         {"_deg", "deg"},          {"_rad", "rad"},      {"_kg", "kg"},
      {"_flag", "flag"},   {"_fraction", "-"},       {"_ratio", "-"},      {"_efficiency", "-"}};
  auto ends_with = [&](const char* suffix) {
    const std::size_t n = std::char_traits<char>::length(suffix);
    return name.size() > n && name.compare(name.size() - n, n, suffix) == 0;
  };
  for (const auto& [suffix, unit] : kSuffixes) {
    if (ends_with(suffix)) return unit;
  }
  std::string base = name;
  for (const char* prefix : {"true_", "meas_", "state_"}) {
    if (base.rfind(prefix, 0) == 0) base = base.substr(std::char_traits<char>::length(prefix));
  }
  static const char* kDimensionless[] = {
      "pitch_ratio", "advance_ratio", "kt", "kq", "eta0", "fuel_index", "handle",
      "handle_effective", "pitch_ratio_ref", "fuel_index_command", "governor_integrator",
      "total_efficiency", "wake_fraction", "thrust_deduction", "overload_pitch_reduction",
      "load_fraction", "run", "faults_active", "propeller_extrapolated",
      "fault_diesel_gain_change", "fault_thrust_factor", "fault_torque_factor",
      "fault_pitch_sensor_offset"};
  for (const char* d : kDimensionless) {
    if (base == d) return "-";
  }
  if (base == "fault_shaft_speed_sensor_offset") return "rev/s";
  return "";
}

TableDescription DescribeTable(const train::Table& table) {
  TableDescription d;
  d.source = table.source();
  d.rows = static_cast<long>(table.num_rows());
  d.comments = table.comments();
  for (const std::string& name : table.column_names()) {
    ColumnDescription c;
    c.name = name;
    if (table.IsTextColumn(name)) {
      c.text = true;
      c.unit = "text";
      for (const std::string& v : table.TextColumn(name)) {
        auto it = std::find_if(c.counts.begin(), c.counts.end(),
                               [&](const auto& p) { return p.first == v; });
        if (it == c.counts.end()) {
          c.counts.emplace_back(v, 1);
        } else {
          ++it->second;
        }
      }
    } else {
      c.unit = UnitOfColumn(name);
      const Eigen::Ref<const Eigen::VectorXd> col = table.Column(name);
      double sum = 0.0;
      bool first = true;
      for (Eigen::Index i = 0; i < col.size(); ++i) {
        const double v = col[i];
        if (!std::isfinite(v)) continue;
        if (first) {
          c.min = c.max = v;
          first = false;
        }
        c.min = std::min(c.min, v);
        c.max = std::max(c.max, v);
        sum += v;
        ++c.finite;
      }
      c.mean = c.finite > 0 ? sum / static_cast<double>(c.finite) : 0.0;
    }
    d.columns.push_back(std::move(c));
  }
  return d;
}

std::string TableDescription::ToText() const {
  std::ostringstream out;
  out << source << ": " << rows << " rows, " << columns.size() << " columns\n";
  for (const std::string& c : comments) out << "  #" << c << "\n";
  out << "  " << std::left << std::setw(34) << "column" << std::setw(9) << "unit"
      << std::right << std::setw(15) << "min" << std::setw(15) << "max" << std::setw(15)
      << "mean" << "\n";
  for (const ColumnDescription& c : columns) {
    out << "  " << std::left << std::setw(34) << c.name << std::setw(9)
        << (c.unit.empty() ? "?" : c.unit) << std::right;
    if (c.text) {
      out << "  ";
      for (std::size_t i = 0; i < c.counts.size(); ++i) {
        out << (i ? ", " : "") << c.counts[i].first << " " << c.counts[i].second;
      }
    } else if (c.finite == 0) {
      // No finite value (a header-only file, or only nan/inf): no range to print.
      out << std::setw(15) << "-" << std::setw(15) << "-" << std::setw(15) << "-";
      if (rows > 0) out << "  (" << rows << " not finite)";
    } else {
      out << std::setprecision(7) << std::setw(15) << c.min << std::setw(15) << c.max
          << std::setw(15) << c.mean;
      if (c.finite < rows) out << "  (" << rows - c.finite << " not finite)";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace propsense::plant
