#include "simulation/run_checks.h"

#include "internal/param_check.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>

#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

using internal::Num;  // six significant digits, as the other messages

std::string ScenarioName(const Scenario& scenario) {
  return scenario.source_file.empty() ? "scenario '" + scenario.name + "'" : scenario.source_file;
}
std::string ShipName(const ShipConfig& config) {
  return config.source_file.empty() ? "ship '" + config.name + "'" : config.source_file;
}

// RK4's stability function (Hairer & Wanner, Solving ODEs II, sec. IV.2, eq. 2.9 for s = 4):
// one step multiplies a mode exp(lambda t) by R(z), z = lambda h.
double Rk4Amplification(std::complex<double> z) {
  return std::abs(1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0);
}

// The ship-file key that sets each state's time scale.
const char* StateKey(int state) {
  switch (state) {
    case kPitchRatioState: return "pitch_actuator.gain_per_s";
    case kShaftSpeedState: return "shaft.inertia_kgm2";
    case kEngineTorqueState: return "engine.torque_time_constant_s";
    default: return "hull.added_mass_coefficient";
  }
}
const char* StateName(int state) {
  switch (state) {
    case kPitchRatioState: return "pitch";
    case kShaftSpeedState: return "shaft speed";
    case kEngineTorqueState: return "engine torque";
    default: return "ship speed";
  }
}

}  // namespace

void CheckExternalForce(const Ship& ship, const ShipConfig& config, const Scenario& scenario) {
  if (!ship.resistance || !(config.hull_table_max_speed_mps > 0.0)) return;
  double limit = 0.0;
  try {
    limit = std::abs(ship.resistance->Resistance(config.hull_table_max_speed_mps,
                                                 scenario.displacement_t));
  } catch (const InputError&) {
    return;  // a resistance model narrower than the table: its own range check applies
  }
  if (!std::isfinite(limit) || limit <= 0.0) return;
  auto check = [&](double value, const std::string& key) {
    if (!(std::abs(value) <= limit)) {
      throw InputError(ScenarioName(scenario) + ": " + key + ": " + Num(value) +
                       " N outside the allowed range [-" + Num(limit) + ", " + Num(limit) +
                       "] N (the hull resistance at " + ShipName(config) +
                       " hull.table_max_speed_mps = " + Num(config.hull_table_max_speed_mps) +
                       " m/s and " + Num(scenario.displacement_t) +
                       " t: a larger force alone would drive the ship beyond the hull table)");
    }
  };
  check(scenario.external_force_n.initial_value, "external_force_n.initial");
  for (std::size_t i = 0; i < scenario.external_force_n.events.size(); ++i) {
    check(scenario.external_force_n.events[i].value,
          "external_force_n.events[" + std::to_string(i) + "].value");
  }
}

void CheckStepStability(const PropulsionPlant& plant, const ShipConfig& config,
                        const Scenario& scenario, const PlantState& x0, const PlantInput& input0) {
  const double h = scenario.step_s;
  if (!x0.allFinite()) return;
  // Jacobian of the right-hand side at the initial steady state, by central differences.
  Eigen::Matrix4d jacobian;
  const PlantFaultValues no_faults;
  for (int j = 0; j < kPlantStateSize; ++j) {
    const double dx = 1e-6 * std::max(std::abs(x0[j]), 1.0);
    PlantState up = x0, down = x0, f_up, f_down;
    up[j] += dx;
    down[j] -= dx;
    try {
      plant.Derivative(up, input0, no_faults, 0.0, &f_up);
      plant.Derivative(down, input0, no_faults, 0.0, &f_down);
    } catch (const InputError&) {
      return;  // at the edge of a table: the run's own checks report it
    }
    jacobian.col(j) = (f_up - f_down) / (2.0 * dx);
  }
  if (!jacobian.allFinite()) return;
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(jacobian);
  if (solver.info() != Eigen::Success) return;
  for (int k = 0; k < kPlantStateSize; ++k) {
    const std::complex<double> lambda = solver.eigenvalues()[k];
    if (!(lambda.real() < 0.0) || !(Rk4Amplification(lambda * h) > 1.0 + 1e-9)) continue;
    // The largest stable step for this mode (|R| <= 1 on (0, h_max]), by bisection.
    double lo = 0.0, hi = h;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (Rk4Amplification(lambda * mid) <= 1.0 ? lo : hi) = mid;
    }
    // The state that dominates the mode, relative to the state's own size.
    const Eigen::Vector4cd v = solver.eigenvectors().col(k);
    int state = 0;
    double best = -1.0;
    for (int i = 0; i < kPlantStateSize; ++i) {
      const double weight = std::abs(v[i]) / std::max(std::abs(x0[i]), 1e-3);
      if (weight > best) best = weight, state = i;
    }
    throw InputError(
        ScenarioName(scenario) + ": step_s: " + Num(h) + " s is too long for RK4 with " +
        ShipName(config) + ": the " + StateName(state) + " mode decays at " +
        Num(-lambda.real()) + " 1/s (time constant " + Num(-1.0 / lambda.real()) +
        " s) at the initial steady state and RK4 amplifies it; allowed step_s <= " + Num(lo) +
        " s, or a slower mode (" + ShipName(config) + " " + StateKey(state) + ")");
  }
}

std::string RunErrorContext(const ShipConfig& config, const Scenario& scenario,
                            const std::string& what) {
  std::string hint;
  if (what.find("ship_speed_mps") != std::string::npos) {
    hint = "; the ship speed is bounded by " + ShipName(config) + " hull.table_max_speed_mps (" +
           Num(config.hull_table_max_speed_mps) + " m/s) and driven by " + ScenarioName(scenario) +
           " external_force_n and command and " + ShipName(config) + " engine.rated_power_kw";
  }
  if (what.find("ship_speed_mps") != std::string::npos ||
      what.find("non-finite") != std::string::npos) {
    hint += "; a run that diverges points at " + ScenarioName(scenario) + " step_s (" +
            Num(scenario.step_s) + " s) against " + ShipName(config) +
            " shaft.inertia_kgm2, engine.torque_time_constant_s and the governor and speed "
            "controller gains";
  }
  return ScenarioName(scenario) + " with " + ShipName(config) + ", during the run: " + what + hint;
}

}  // namespace propsense::plant
