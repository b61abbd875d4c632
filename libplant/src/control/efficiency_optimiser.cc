#include "propsense/plant/control/efficiency_optimiser.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <nlopt.hpp>

#include "internal/param_check.h"
#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

struct Problem {
  const PropulsionPlant* plant = nullptr;
  double speed_mps = 0.0;
  double displacement_t = 0.0;
  double resistance_n = 0.0;
  double fuel_scale_kgps = 1.0;
  double max_load_ratio = 1.0;
  int evaluations = 0;
  // The last steady point evaluated: COBYLA asks for the objective and both constraints at the
  // same (n, P/D), and Steady is a pure function of it, so one evaluation serves all three.
  bool has_last = false;
  double last_n = 0.0, last_pitch = 0.0;
  PropulsionPlant::SteadyPoint last;
};

PropulsionPlant::SteadyPoint Evaluate(const Problem& p, double n, double pitch) {
  return p.plant->Steady(n, pitch, p.speed_mps, p.displacement_t, PlantFaultValues{});
}

// Same bits, not only equal values: -0.0 == 0.0, yet Steady need not give the same result.
bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

const PropulsionPlant::SteadyPoint& EvaluateOnce(Problem* p, double n, double pitch) {
  if (!p->has_last || !SameBits(n, p->last_n) || !SameBits(pitch, p->last_pitch)) {
    p->last = Evaluate(*p, n, pitch);
    p->last_n = n;
    p->last_pitch = pitch;
    p->has_last = true;
  }
  return p->last;
}

double Objective(unsigned /*size*/, const double* x, double* gradient, void* data) {
  auto* p = static_cast<Problem*>(data);
  ++p->evaluations;
  if (gradient != nullptr) return std::numeric_limits<double>::quiet_NaN();
  return EvaluateOnce(p, x[0], x[1]).outputs.total_fuel_flow_kgps / p->fuel_scale_kgps;
}

double ThrustBalance(unsigned /*size*/, const double* x, double* /*gradient*/, void* data) {
  auto* p = static_cast<Problem*>(data);
  return EvaluateOnce(p, x[0], x[1]).net_force_n / p->resistance_n;
}

double TorqueMargin(unsigned /*size*/, const double* x, double* /*gradient*/, void* data) {
  auto* p = static_cast<Problem*>(data);
  const PlantOutputs& o = EvaluateOnce(p, x[0], x[1]).outputs;
  // <= 0 inside the envelope less the margin
  return o.engine_torque_nm / o.torque_limit_nm - p->max_load_ratio;
}

// Pitch that balances thrust at shaft speed n (bisection; thrust grows with pitch), or NaN.
double BalancingPitch(const Problem& p, double n, double lo, double hi) {
  const PropulsionPlant::PitchSearch search =
      p.plant->PitchSearchAt(n, p.speed_mps, p.displacement_t, PlantFaultValues{});
  double f_lo = search.NetForce(lo);
  if (f_lo > 0.0 || search.NetForce(hi) < 0.0) return std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    // Once lo and hi are neighbouring doubles the midpoint rounds to one of them, whose force
    // is known (f(hi) is never < 0; f(lo) is f_lo): the same step without evaluating it again.
    // From there on the bracket stays as it is.
    const double f = mid == hi ? 0.0 : (mid == lo ? f_lo : search.NetForce(mid));
    if (f < 0.0) {
      lo = mid;
      f_lo = f;
    } else {
      hi = mid;
    }
    if (mid == lo && mid == hi) break;  // collapsed: every further step leaves it so
  }
  return 0.5 * (lo + hi);
}

OperatingPoint Describe(const Problem& p, double n, double pitch) {
  const PropulsionPlant::SteadyPoint s = Evaluate(p, n, pitch);
  OperatingPoint op;
  op.ship_speed_mps = p.speed_mps;
  op.shaft_speed_rps = n;
  op.pitch_ratio = pitch;
  op.total_fuel_flow_kgps = s.outputs.total_fuel_flow_kgps;
  op.brake_power_w = s.outputs.brake_power_w;
  op.engine_torque_nm = s.engine_torque_nm;
  op.load_ratio = s.engine_torque_nm / s.outputs.torque_limit_nm;
  return op;
}

}  // namespace

bool EfficiencyOptimiserOptions::IsValid(std::string* error) const {
  internal::ParamCheck c(error);
  c.Positive("min_shaft_speed_rps", min_shaft_speed_rps);
  c.Positive("max_shaft_speed_rps", max_shaft_speed_rps);
  c.Require(!c.ok() || max_shaft_speed_rps > min_shaft_speed_rps, "max_shaft_speed_rps",
            "must be greater than min_shaft_speed_rps");
  c.NonNegative("min_pitch_ratio", min_pitch_ratio);
  c.Positive("max_pitch_ratio", max_pitch_ratio);
  c.Require(!c.ok() || max_pitch_ratio > min_pitch_ratio, "max_pitch_ratio",
            "must be greater than min_pitch_ratio");
  c.Require(!c.ok() || (max_load_ratio > 0.0 && max_load_ratio <= 1.0), "max_load_ratio",
            "must be in (0, 1]");
  c.Require(!c.ok() || grid_points >= 3, "grid_points", "must be >= 3");
  c.Positive("relative_tolerance", relative_tolerance);
  c.Require(!c.ok() || max_evaluations > 0, "max_evaluations", "must be > 0");
  c.Positive("thrust_balance_tolerance", thrust_balance_tolerance);
  return c.ok();
}

OperatingPoint OptimiseOperatingPoint(const PropulsionPlant& plant, double ship_speed_mps,
                                      double displacement_t,
                                      const EfficiencyOptimiserOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("efficiency optimiser: " + error);
  if (!(ship_speed_mps > 0.0)) throw InputError("efficiency optimiser: ship speed must be > 0");
  Problem p;
  p.plant = &plant;
  p.speed_mps = ship_speed_mps;
  p.displacement_t = displacement_t;
  p.resistance_n = plant.ship().Resistance(ship_speed_mps, displacement_t, 0.0);
  p.fuel_scale_kgps = 1.0;
  p.max_load_ratio = options.max_load_ratio;

  // Starting point: along a grid of shaft speeds, the thrust-balancing pitch with least fuel.
  double best_n = std::numeric_limits<double>::quiet_NaN(), best_pitch = best_n;
  double best_fuel = std::numeric_limits<double>::infinity();
  for (int i = 0; i < options.grid_points; ++i) {
    const double n = options.min_shaft_speed_rps +
                     (options.max_shaft_speed_rps - options.min_shaft_speed_rps) * i /
                         (options.grid_points - 1);
    const double pitch = BalancingPitch(p, n, options.min_pitch_ratio, options.max_pitch_ratio);
    if (!std::isfinite(pitch)) continue;
    const OperatingPoint op = Describe(p, n, pitch);
    if (op.load_ratio > options.max_load_ratio) continue;
    if (op.total_fuel_flow_kgps < best_fuel) {
      best_fuel = op.total_fuel_flow_kgps;
      best_n = n;
      best_pitch = pitch;
    }
  }
  if (!std::isfinite(best_fuel)) {
    OperatingPoint op;
    op.ship_speed_mps = ship_speed_mps;
    op.message = "no shaft speed and pitch inside the engine envelope (less the torque margin) "
                 "reach this speed";
    return op;
  }
  p.fuel_scale_kgps = best_fuel;

  nlopt::opt opt(nlopt::LN_COBYLA, 2);
  opt.set_lower_bounds({options.min_shaft_speed_rps, options.min_pitch_ratio});
  opt.set_upper_bounds({options.max_shaft_speed_rps, options.max_pitch_ratio});
  opt.set_min_objective(Objective, &p);
  opt.add_equality_constraint(ThrustBalance, &p, options.thrust_balance_tolerance * 0.1);
  opt.add_inequality_constraint(TorqueMargin, &p, 1e-9);
  opt.set_xtol_rel(options.relative_tolerance);
  opt.set_maxeval(options.max_evaluations);
  opt.set_initial_step({0.02 * (options.max_shaft_speed_rps - options.min_shaft_speed_rps),
                        0.02 * (options.max_pitch_ratio - options.min_pitch_ratio)});
  std::vector<double> x = {best_n, best_pitch};
  double value = 0.0;
  std::string result;
  try {
    result = std::to_string(static_cast<int>(opt.optimize(x, value)));
  } catch (const std::exception& e) {
    result = std::string("nlopt: ") + e.what();
  }
  OperatingPoint op = Describe(p, x[0], x[1]);
  const double balance = std::abs(ThrustBalance(2, x.data(), nullptr, &p));
  const bool refined_ok = balance <= options.thrust_balance_tolerance && op.load_ratio <= options.max_load_ratio + 1e-6 &&
                          op.total_fuel_flow_kgps <= best_fuel * (1.0 + 1e-9);
  if (!refined_ok) {
    // Keep the grid point (re-balanced exactly) when the refinement did not improve on it.
    op = Describe(p, best_n, best_pitch);
    op.message = "grid point kept (COBYLA result " + result + " not better)";
  } else {
    op.message = "COBYLA result " + result;
  }
  op.feasible = true;
  return op;
}

OperatingPointTable BuildOperatingPointTable(const PropulsionPlant& plant, double displacement_t,
                                             double max_speed_mps, double speed_step_mps,
                                             const EfficiencyOptimiserOptions& options) {
  if (!(speed_step_mps > 0.0) || !(max_speed_mps >= speed_step_mps)) {
    throw InputError("efficiency optimiser: need 0 < speed_step_mps <= max_speed_mps");
  }
  OperatingPointTable table;
  for (int i = 1;; ++i) {
    const double u = i * speed_step_mps;
    if (u > max_speed_mps + 1e-9) break;
    const OperatingPoint op = OptimiseOperatingPoint(plant, u, displacement_t, options);
    if (!op.feasible) {
      // Below the lowest feasible speed (even the least thrust of the bounds is too much) keep
      // looking; above the highest (engine envelope) stop.
      if (table.shaft_speed_rps.x.empty()) continue;
      break;
    }
    table.shaft_speed_rps.x.push_back(u);
    table.shaft_speed_rps.y.push_back(op.shaft_speed_rps);
    table.pitch_ratio.x.push_back(u);
    table.pitch_ratio.y.push_back(op.pitch_ratio);
    table.max_feasible_speed_mps = u;
  }
  if (table.shaft_speed_rps.x.empty()) {
    throw RunError("efficiency optimiser: no feasible operating point at any speed");
  }
  return table;
}

}  // namespace propsense::plant
