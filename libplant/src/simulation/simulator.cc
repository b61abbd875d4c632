#include "propsense/plant/simulation/simulator.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "propsense/plant/control/efficiency_optimiser.h"
#include "propsense/plant/simulation/integrator.h"
#include "simulation/run_checks.h"
#include "propsense/plant/propulsion/sensors.h"
#include "propsense/train/csv.h"
#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

// Whole number of steps in a period, or InputError naming the scenario's step_s (the value a
// user changes) and the period with the file that sets it.
long StepsPerPeriod(double period_s, double step_s, const std::string& name, const Scenario& scenario,
                    const std::string& period_file) {
  const double ratio = period_s / step_s;
  const long k = std::lround(ratio);
  if (k < 1 || std::abs(ratio - static_cast<double>(k)) > 1e-6 * ratio) {
    throw InputError(scenario.source_file + ": step_s (" + train::FormatDouble(step_s) +
                     " s) must divide " + name + " (" + train::FormatDouble(period_s) + " s, " +
                     period_file + ") a whole number of times");
  }
  return k;
}

// True sensor quantities (cheap: no propeller or hull evaluation).
SensorValues SensorTruth(const PropulsionPlant& plant, const PlantState& x,
                         const PlantInput& input, const PlantFaultValues& faults) {
  const double engine_speed = plant.shaft().EngineSpeed(x[kShaftSpeedState]);
  const double brake_power = plant.engine().BrakePower(x[kEngineTorqueState], engine_speed);
  SensorValues v;
  v[static_cast<int>(SensorId::kPitchRatio)] = x[kPitchRatioState];
  v[static_cast<int>(SensorId::kShaftSpeed)] = x[kShaftSpeedState];
  v[static_cast<int>(SensorId::kShipSpeed)] = x[kShipSpeedState];
  v[static_cast<int>(SensorId::kFuelIndex)] = input.fuel_index;
  v[static_cast<int>(SensorId::kFuelFlow)] =
      plant.engine().FuelFlow(brake_power, engine_speed, faults.diesel_gain_change);
  v[static_cast<int>(SensorId::kShaftTorque)] = plant.shaft().ShaftTorque(x[kEngineTorqueState]);
  v[static_cast<int>(SensorId::kBrakePower)] = brake_power;
  v[static_cast<int>(SensorId::kMeanEffectivePressure)] =
      plant.engine().MeanEffectivePressure(brake_power, engine_speed);
  return v;
}

std::vector<std::string> LogColumns(bool speed_demand) {
  std::vector<std::string> c = {"time_s",
                                speed_demand ? "speed_demand_mps" : "handle",
                                "displacement_t",
                                "external_force_n",
                                "handle_effective",
                                "shaft_speed_ref_rps",
                                "pitch_ratio_ref",
                                "overload_pitch_reduction",
                                "pitch_control_per_s",
                                "fuel_index_command",
                                "governor_integrator",
                                "state_pitch_ratio",
                                "state_shaft_speed_rps",
                                "state_engine_torque_nm",
                                "state_ship_speed_mps"};
  for (int i = 0; i < kSensorCount; ++i) {
    c.push_back(std::string("true_") + ToString(static_cast<SensorId>(i)));
  }
  for (const char* name :
       {"engine_speed_rps", "torque_limit_nm", "propeller_thrust_n", "propeller_torque_nm",
        "friction_torque_nm", "advance_ratio", "wake_fraction", "thrust_deduction",
        "hull_resistance_n", "effective_power_w", "total_brake_power_w", "total_fuel_flow_kgps",
        "propeller_extrapolated"}) {
    c.push_back(name);
  }
  for (int i = 0; i < kSensorCount; ++i) {
    c.push_back(std::string("meas_") + ToString(static_cast<SensorId>(i)));
  }
  for (const char* name :
       {"fault_pitch_leak_rate_per_s", "fault_diesel_gain_change",
        "fault_added_resistance_fraction", "fault_thrust_factor", "fault_torque_factor",
        "fault_pitch_sensor_offset", "fault_shaft_speed_sensor_offset", "faults_active"}) {
    c.push_back(name);
  }
  return c;
}

nlohmann::json OutputsJson(const PlantOutputs& o) {
  return {{"ship_speed_mps", o.ship_speed_mps},
          {"shaft_speed_rps", o.shaft_speed_rps},
          {"pitch_ratio", o.pitch_ratio},
          {"fuel_index", o.fuel_index},
          {"engine_torque_nm", o.engine_torque_nm},
          {"torque_limit_nm", o.torque_limit_nm},
          {"brake_power_w", o.brake_power_w},
          {"total_brake_power_w", o.total_brake_power_w},
          {"mean_effective_pressure_pa", o.mean_effective_pressure_pa},
          {"total_fuel_flow_kgps", o.total_fuel_flow_kgps},
          {"hull_resistance_n", o.hull_resistance_n},
          {"total_thrust_n", o.total_thrust_n},
          {"advance_ratio", o.advance_ratio},
          {"wake_fraction", o.wake_fraction},
          {"thrust_deduction", o.thrust_deduction}};
}

// Valid options and scenario, and a displacement within the ship file's loading conditions.
void CheckRun(const ShipConfig& config, const Scenario& scenario,
              const SimulationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("simulation options: " + error);
  if (!scenario.IsValid(&error)) throw InputError(scenario.source_file + ": " + error);
  const double delta = scenario.displacement_t;
  if (delta < config.hull.min_displacement_t() - 1e-9 ||
      delta > config.hull.max_displacement_t() + 1e-9) {
    throw InputError(scenario.source_file + ": displacement_t: " + std::to_string(delta) +
                     " t is outside the ship's loading conditions [" +
                     std::to_string(config.hull.min_displacement_t()) + ", " +
                     std::to_string(config.hull.max_displacement_t()) + "] t");
  }
}

}  // namespace

bool SimulationOptions::IsValid(std::string* error) const {
  if (!record_log && !log_path.empty()) {
    if (error != nullptr) *error = "log_path: a log can only be written with record_log";
    return false;
  }
  return true;
}

SteadyState SteadyStateAtSetpoints(const Ship& ship, const ShipConfig& config,
                                   const Setpoints& setpoints, double displacement_t,
                                   double external_force_n) {
  SteadyState s;
  s.setpoints = setpoints;
  const PropulsionPlant& plant = ship.plant;
  const PlantFaultValues no_faults;
  const double pitch = plant.actuator().ClampPitch(setpoints.pitch_ratio);
  s.setpoints.pitch_ratio = pitch;
  auto net = [&](double u) {
    return plant.SteadyNetForce(setpoints.shaft_speed_rps, pitch, u, displacement_t, no_faults) +
           external_force_n;
  };
  double lo = 0.0, hi = config.hull_table_max_speed_mps;
  double u = 0.0;
  if (net(lo) <= 0.0) {
    u = 0.0;
  } else if (net(hi) >= 0.0) {
    u = hi;
  } else {
    for (int i = 0; i < 80; ++i) {
      const double mid = 0.5 * (lo + hi);
      (net(mid) > 0.0 ? lo : hi) = mid;
    }
    u = 0.5 * (lo + hi);
  }
  s.point = plant.Steady(setpoints.shaft_speed_rps, pitch, u, displacement_t, no_faults);
  s.point.net_force_n += external_force_n;
  s.fuel_index = s.point.outputs.fuel_index;
  s.within_envelope = s.point.engine_torque_nm <= s.point.outputs.torque_limit_nm * (1 + 1e-9) &&
                      s.fuel_index <= config.governor.max_fuel_index &&
                      s.fuel_index >= config.governor.min_fuel_index;
  return s;
}

SteadyState SteadyStateAtHandle(const Ship& ship, const ShipConfig& config, CombinatorMode mode,
                                double handle, double displacement_t) {
  SteadyState s = SteadyStateAtSetpoints(
      ship, config, ship.combinator.FromHandle(mode, handle), displacement_t);
  s.handle = handle;
  return s;
}

namespace {
SimulationReport RunSimulation(const Ship& ship_model, const ShipConfig& config,
                               const Scenario& scenario, const SimulationOptions& options);
}  // namespace

SimulationReport Simulate(const ShipConfig& config, const Scenario& scenario,
                          const SimulationOptions& options) {
  CheckRun(config, scenario, options);
  const std::unique_ptr<Ship> ship = BuildShip(config, scenario.displacement_t);
  return Simulate(*ship, config, scenario, options);
}

// Errors the physics raises during a run get the files and keys that bound it; errors of the
// checks before the run already name them.
SimulationReport Simulate(const Ship& ship_model, const ShipConfig& config,
                          const Scenario& scenario, const SimulationOptions& options) {
  const std::string own = scenario.source_file + ":";
  try {
    return RunSimulation(ship_model, config, scenario, options);
  } catch (const InputError& e) {
    if (!scenario.source_file.empty() && std::string_view(e.what()).substr(0, own.size()) == own) throw;
    throw InputError(RunErrorContext(config, scenario, e.what()));
  }
}

namespace {
SimulationReport RunSimulation(const Ship& ship_model, const ShipConfig& config,
                               const Scenario& scenario, const SimulationOptions& options) {
  CheckRun(config, scenario, options);
  CheckExternalForce(ship_model, config, scenario);
  const double h = scenario.step_s;
  const std::string ship_file = config.source_file + " control_periods";
  const long sensor_every =
      StepsPerPeriod(config.periods.sensor_period_s, h, "sensor_period_s", scenario, ship_file);
  const long pitch_every = StepsPerPeriod(config.periods.pitch_controller_period_s, h,
                                          "pitch_controller_period_s", scenario, ship_file);
  const long governor_every =
      StepsPerPeriod(config.periods.governor_period_s, h, "governor_period_s", scenario, ship_file);
  const long upper_every = StepsPerPeriod(config.periods.upper_level_period_s, h,
                                          "upper_level_period_s", scenario, ship_file);
  const long log_every =
      StepsPerPeriod(scenario.log_period_s, h, "log_period_s", scenario, "the scenario");
  const long steps = std::lround(scenario.duration_s / h);
  const double delta = scenario.displacement_t;
  const Ship* const ship = &ship_model;
  const PropulsionPlant& plant = ship->plant;
  const FaultSchedule faults(scenario.faults);
  const bool speed_demand = CommandIsSpeedDemand(scenario.mode);

  OperatingPointTable optimiser_table;
  if (scenario.mode == CombinatorMode::kEfficiency) {
    optimiser_table = BuildOperatingPointTable(plant, delta, config.hull_table_max_speed_mps,
                                               config.optimiser_speed_step_mps,
                                               config.efficiency_optimiser);
  }
  auto efficiency_setpoints = [&](double speed) {
    if (speed <= 0.0) return ship->combinator.FromHandle(CombinatorMode::kEconomy, 0.0);
    const Setpoints stop = ship->combinator.FromHandle(CombinatorMode::kEconomy, 0.0);
    const double first = optimiser_table.shaft_speed_rps.x.front();
    if (speed < first) {  // blend from the stop set point to the first optimised point
      const double f = speed / first;
      return Setpoints{stop.shaft_speed_rps + f * (optimiser_table.shaft_speed_rps.y.front() -
                                                   stop.shaft_speed_rps),
                       stop.pitch_ratio +
                           f * (optimiser_table.pitch_ratio.y.front() - stop.pitch_ratio)};
    }
    return Setpoints{optimiser_table.shaft_speed_rps.Evaluate(speed),
                     optimiser_table.pitch_ratio.Evaluate(speed)};
  };

  // ---- initial steady state at the initial command ----
  const double command0 = scenario.command.Evaluate(0.0);
  double handle = 0.0;
  Setpoints setpoints;
  if (scenario.mode == CombinatorMode::kSetSpeed) {
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      const double u =
          SteadyStateAtHandle(*ship, config, scenario.mode, mid, delta).point.outputs.ship_speed_mps;
      (u < command0 ? lo : hi) = mid;
    }
    handle = 0.5 * (lo + hi);
    setpoints = ship->combinator.FromHandle(scenario.mode, handle);
  } else if (scenario.mode == CombinatorMode::kEfficiency) {
    setpoints = efficiency_setpoints(command0);
  } else {
    handle = command0;
    setpoints = ship->combinator.FromHandle(scenario.mode, handle);
  }
  const SteadyState trim = SteadyStateAtSetpoints(*ship, config, setpoints, delta);
  PlantState x;
  x << trim.setpoints.pitch_ratio, setpoints.shaft_speed_rps, trim.point.engine_torque_nm,
      trim.point.outputs.ship_speed_mps;

  GovernorState governor_state;
  governor_state.integrator = trim.fuel_index;
  OverloadControlState overload_state;
  ShipSpeedControllerState speed_state;
  speed_state.integrator = handle;
  speed_state.handle = handle;

  const std::uint64_t seed = options.seed.value_or(scenario.seed);
  SensorBank sensors(config.sensors, seed);
  SensorValues measured = SensorTruth(plant, x, PlantInput{0, trim.fuel_index, delta, 0}, {});
  PlantInput input;
  input.displacement_t = delta;
  input.fuel_index = trim.fuel_index;
  double pitch_ref = trim.setpoints.pitch_ratio;
  CheckStepStability(plant, config, scenario, x, input);

  SimulationReport report;
  report.ship_name = config.name;
  report.scenario_name = scenario.name;
  report.mode = ToString(scenario.mode);
  report.displacement_t = delta;
  report.seed = seed;
  report.steps = steps;
  report.step_s = h;
  report.initial = trim.point.outputs;
  report.propeller_tip_immersion_m = config.hull.PropellerTipImmersion(delta);
  report.propeller_tip_immersion_low = report.propeller_tip_immersion_m < config.min_tip_immersion_m;
  for (const FaultSpec& f : scenario.faults) report.faults.push_back(f.Describe());

  const std::vector<std::string> columns = LogColumns(speed_demand);
  const std::size_t width = columns.size();
  std::vector<double> rows;
  if (options.record_log) rows.reserve(width * static_cast<std::size_t>(steps / log_every + 2));

  const double gear = plant.shaft().parameters().gear_ratio;
  RungeKutta4<PlantState> stepper;
  // T_ext(t) and the plant faults at t are pure functions of t, remembered for the last t asked:
  // a step samples them at t (the loop, then RK4's first stage), t + h/2 (two stages) and t + h.
  struct TimeInputs {
    double time_s = std::numeric_limits<double>::quiet_NaN();  // never equal: nothing yet
    double external_force_n = 0.0;
    PlantFaultValues faults;
  } at_time;
  auto time_inputs = [&](double t) -> const TimeInputs& {
    if (!(at_time.time_s == t)) {
      at_time.time_s = t;
      at_time.external_force_n = scenario.external_force_n.Evaluate(t);
      at_time.faults = faults.PlantFaults(t);
    }
    return at_time;
  };
  auto system = [&](const PlantState& state, double t, PlantState* dxdt) {
    const TimeInputs& now = time_inputs(t);
    PlantInput stage_input = input;
    stage_input.external_force_n = now.external_force_n;
    plant.Derivative(state, stage_input, now.faults, t, dxdt);
  };

  const double window_start_s = static_cast<double>(steps) * h - kSteadyWindow_s;
  double window_u_min = INFINITY, window_u_max = -INFINITY;
  double window_n_min = INFINITY, window_n_max = -INFINITY;
  auto thread_cpu_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const double cpu_start = thread_cpu_s();
  const auto wall_start = std::chrono::steady_clock::now();
  double command = command0;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    input.external_force_n = time_inputs(t).external_force_n;
    const PlantFaultValues plant_faults = time_inputs(t).faults;
    if (k % sensor_every == 0) {
      sensors.Measure(SensorTruth(plant, x, input, plant_faults), faults.SensorFaults(t),
                      &measured);
    }
    const double measured_n = measured[static_cast<int>(SensorId::kShaftSpeed)];
    if (k % upper_every == 0) {
      command = scenario.command.Evaluate(t);
      switch (scenario.mode) {
        case CombinatorMode::kManoeuvring:
        case CombinatorMode::kEconomy:
          handle = command;
          setpoints = ship->combinator.FromHandle(scenario.mode, handle);
          break;
        case CombinatorMode::kSetSpeed:
          handle = ship->ship_speed_controller.Step(
              &speed_state, command, measured[static_cast<int>(SensorId::kShipSpeed)],
              config.periods.upper_level_period_s);
          setpoints = ship->combinator.FromHandle(scenario.mode, handle);
          break;
        case CombinatorMode::kEfficiency:
          setpoints = efficiency_setpoints(command);
          break;
      }
    }
    if (k % governor_every == 0) {
      const double limit = plant.engine().MaxFuelIndex(gear * measured_n);
      const GovernorOutput g =
          ship->governor.Step(&governor_state, setpoints.shaft_speed_rps, measured_n, limit,
                              config.periods.governor_period_s);
      input.fuel_index = g.fuel_index;
      const double load_ratio = plant.engine().torque_gain_nm() * g.fuel_index /
                                plant.engine().TorqueLimit(gear * measured_n);
      ship->overload_control.Step(&overload_state, load_ratio, config.periods.governor_period_s);
    }
    if (k % pitch_every == 0) {
      pitch_ref = plant.actuator().ClampPitch(setpoints.pitch_ratio - overload_state.pitch_reduction);
      input.pitch_control_per_s = plant.actuator().ControlSignal(
          pitch_ref, measured[static_cast<int>(SensorId::kPitchRatio)]);
    }
    if (options.record_log && k % log_every == 0) {
      const PlantOutputs o = plant.Outputs(x, input, plant_faults);
      const SensorValues truth = SensorTruth(plant, x, input, plant_faults);
      const SensorFaultValues sensor_faults = faults.SensorFaults(t);
      rows.insert(rows.end(), {t, command, delta, input.external_force_n, handle,
                               setpoints.shaft_speed_rps, pitch_ref,
                               overload_state.pitch_reduction, input.pitch_control_per_s,
                               input.fuel_index, governor_state.integrator, x[0], x[1], x[2],
                               x[3]});
      rows.insert(rows.end(), truth.begin(), truth.end());
      rows.insert(rows.end(),
                  {o.engine_speed_rps, o.torque_limit_nm, o.propeller_thrust_n,
                   o.propeller_torque_nm, o.friction_torque_nm, o.advance_ratio, o.wake_fraction,
                   o.thrust_deduction, o.hull_resistance_n, o.effective_power_w,
                   o.total_brake_power_w, o.total_fuel_flow_kgps,
                   o.propeller_extrapolated ? 1.0 : 0.0});
      rows.insert(rows.end(), measured.begin(), measured.end());
      double active = 0.0;
      for (const FaultSpec& f : faults.faults()) active += f.Activation(t) > 0.0 ? 1.0 : 0.0;
      rows.insert(rows.end(),
                  {plant_faults.pitch_leak_rate_per_s, plant_faults.diesel_gain_change,
                   plant_faults.added_resistance_fraction, plant_faults.thrust_coefficient_factor,
                   plant_faults.torque_coefficient_factor,
                   sensor_faults.offset[static_cast<int>(SensorId::kPitchRatio)],
                   sensor_faults.offset[static_cast<int>(SensorId::kShaftSpeed)], active});
      if (o.propeller_extrapolated) ++report.extrapolated_propeller_samples;
    }
    if (t >= window_start_s) {
      window_u_min = std::min(window_u_min, x[kShipSpeedState]);
      window_u_max = std::max(window_u_max, x[kShipSpeedState]);
      window_n_min = std::min(window_n_min, x[kShaftSpeedState]);
      window_n_max = std::max(window_n_max, x[kShaftSpeedState]);
    }
    if (k == steps) break;
    stepper.DoStep(system, &x, t, h);
    plant.Project(&x);
    if (!x.allFinite()) {
      throw RunError(RunErrorContext(config, scenario, "state became non-finite at t = " +
                                                           std::to_string(t + h) + " s"));
    }
  }
  const auto wall_end = std::chrono::steady_clock::now();
  report.cpu_s = thread_cpu_s() - cpu_start;
  report.wall_s = std::chrono::duration<double>(wall_end - wall_start).count();
  report.simulated_s = static_cast<double>(steps) * h;
  report.realtime_factor = report.wall_s > 0.0 ? report.simulated_s / report.wall_s : 0.0;
  report.cpu_realtime_factor = report.cpu_s > 0.0 ? report.simulated_s / report.cpu_s : 0.0;

  const double t_end = report.simulated_s;
  const PlantFaultValues end_faults = faults.PlantFaults(t_end);
  report.final = plant.Outputs(x, input, end_faults);
  PlantState dxdt;
  plant.Derivative(x, input, end_faults, t_end, &dxdt);
  report.final_ship_acceleration_mps2 = dxdt[kShipSpeedState];
  report.final_shaft_acceleration_rps2 = dxdt[kShaftSpeedState];
  report.final_window_speed_range_mps = window_u_max - window_u_min;
  report.final_window_shaft_range_rps = window_n_max - window_n_min;
  report.final_steady = report.final_window_speed_range_mps < kSteadySpeedBand_mps &&
                        report.final_window_shaft_range_rps < kSteadyShaftBand_rps;
  report.faults_active_at_end = faults.ActiveFaults(t_end);

  if (options.record_log) {
    const Eigen::Index n_rows = static_cast<Eigen::Index>(rows.size() / width);
    Eigen::MatrixXd values(n_rows, static_cast<Eigen::Index>(width));
    for (Eigen::Index r = 0; r < n_rows; ++r) {
      for (Eigen::Index c = 0; c < static_cast<Eigen::Index>(width); ++c) {
        values(r, c) = rows[static_cast<std::size_t>(r) * width + static_cast<std::size_t>(c)];
      }
    }
    report.log = train::Table(columns, values);
    report.log.comments().push_back(" propsense simulate: ship " + config.name + ", scenario " +
                                    scenario.name + ", seed " + std::to_string(seed));
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      report.columns.push_back({columns[static_cast<std::size_t>(c)], values.col(c).minCoeff(),
                                values.col(c).maxCoeff(), values(n_rows - 1, c)});
    }
    if (!options.log_path.empty()) {
      train::WriteCsv(options.log_path, report.log);
      report.log_path = options.log_path;
    }
  }
  return report;
}

}  // namespace

std::string SimulationReport::ToText() const {
  std::ostringstream out;
  out << "scenario " << scenario_name << " (" << mode << ", " << displacement_t << " t, seed "
      << seed << ") on " << ship_name << "\n";
  out << "  " << steps << " steps of " << step_s << " s = " << simulated_s << " s simulated in "
      << wall_s << " s wall: realtime factor " << realtime_factor << " (per CPU second "
      << cpu_realtime_factor << ")\n";
  auto line = [&](const char* label, const PlantOutputs& o) {
    out << "  " << label << ": ship speed " << o.ship_speed_mps << " m/s, shaft "
        << o.shaft_speed_rps * 60.0 << " rpm, P/D " << o.pitch_ratio << ", fuel index "
        << o.fuel_index << ", engine torque " << o.engine_torque_nm / 1e3 << " kN m (limit "
        << o.torque_limit_nm / 1e3 << "), brake power " << o.total_brake_power_w / 1e6
        << " MW total, fuel " << o.total_fuel_flow_kgps * 3600.0 / 1000.0 << " t/h\n";
  };
  line("initial", initial);
  line("final  ", final);
  out << "  final state " << (final_steady ? "steady" : "not steady") << " (last "
      << kSteadyWindow_s << " s: ship speed within " << final_window_speed_range_mps
      << " m/s, shaft speed within " << final_window_shaft_range_rps * 60.0 << " rpm)\n";
  out << "  propeller tip immersion " << propeller_tip_immersion_m << " m"
      << (propeller_tip_immersion_low ? " (LOW: below the ship's limit)" : "") << "\n";
  out << "  faults: " << (faults.empty() ? "none" : "") << "\n";
  for (const std::string& f : faults) out << "    " << f << "\n";
  if (!faults_active_at_end.empty()) {
    out << "  active at end: " << faults_active_at_end.size() << "\n";
  }
  for (const ColumnSummary& c : columns) {
    if (c.name.rfind("meas_", 0) == 0 || c.name.rfind("state_", 0) == 0) {
      out << "  " << c.name << ": min " << c.min << ", max " << c.max << ", final " << c.final
          << "\n";
    }
  }
  if (extrapolated_propeller_samples > 0) {
    out << "  propeller outside its validity in " << extrapolated_propeller_samples
        << " logged rows\n";
  }
  if (!log_path.empty()) out << "  log: " << log_path << "\n";
  return out.str();
}

std::string SimulationReport::ToJson() const {
  nlohmann::json j;
  j["ship"] = ship_name;
  j["scenario"] = scenario_name;
  j["mode"] = mode;
  j["displacement_t"] = displacement_t;
  j["seed"] = seed;
  j["steps"] = steps;
  j["step_s"] = step_s;
  j["simulated_s"] = simulated_s;
  j["wall_s"] = wall_s;
  j["realtime_factor"] = realtime_factor;
  j["cpu_s"] = cpu_s;
  j["cpu_realtime_factor"] = cpu_realtime_factor;
  j["initial"] = OutputsJson(initial);
  j["final"] = OutputsJson(final);
  j["final_steady"] = final_steady;
  j["final_ship_acceleration_mps2"] = final_ship_acceleration_mps2;
  j["final_window_speed_range_mps"] = final_window_speed_range_mps;
  j["final_window_shaft_range_rps"] = final_window_shaft_range_rps;
  j["faults"] = faults;
  j["faults_active_at_end"] = faults_active_at_end;
  j["extrapolated_propeller_samples"] = extrapolated_propeller_samples;
  j["propeller_tip_immersion_m"] = propeller_tip_immersion_m;
  j["propeller_tip_immersion_low"] = propeller_tip_immersion_low;
  nlohmann::json cols = nlohmann::json::object();
  for (const ColumnSummary& c : columns) {
    cols[c.name] = {{"min", c.min}, {"max", c.max}, {"final", c.final}};
  }
  j["columns"] = cols;
  if (!log_path.empty()) j["log"] = log_path;
  return j.dump();
}

}  // namespace propsense::plant
