#include "propsense/plant/propulsion/propulsion_plant.h"

#include <string>
#include <utility>

#include "propsense/train/error.h"

namespace propsense::plant {

PropulsionPlant::PropulsionPlant(PitchActuator actuator, DieselEngine engine, Shaft shaft,
                                 ShipMotion ship, std::shared_ptr<const PropellerModel> propeller)
    : actuator_(std::move(actuator)),
      engine_(std::move(engine)),
      shaft_(std::move(shaft)),
      ship_(std::move(ship)),
      propeller_(std::move(propeller)) {
  if (!propeller_) throw InputError("propulsion plant: propeller model missing");
  if (!(propeller_->diameter_m() > 0.0)) {
    throw InputError("propulsion plant: propeller diameter must be > 0");
  }
}

void PropulsionPlant::set_relative_rotative_efficiency(PiecewiseLinear eta_r_by_displacement) {
  std::string error;
  if (!eta_r_by_displacement.x.empty() && !eta_r_by_displacement.IsValid(&error)) {
    throw InputError("propulsion plant: relative rotative efficiency: " + error);
  }
  for (double e : eta_r_by_displacement.y) {
    if (!(e > 0.5 && e < 1.5)) throw InputError("propulsion plant: eta_R must be in (0.5, 1.5)");
  }
  eta_r_ = std::move(eta_r_by_displacement);
}

PropellerForces PropulsionPlant::PropellerAt(double shaft_speed_rps, double ship_speed_mps,
                                             double pitch_ratio, double displacement_t,
                                             const PlantFaultValues& faults) const {
  const double va = ship_.AdvanceSpeed(ship_speed_mps, displacement_t);
  PropellerForces forces = propeller_->Evaluate(shaft_speed_rps, va, pitch_ratio);
  // Behind the hull: Q = Q_open / eta_R (eta_R = Q_open / Q_behind at equal thrust).
  const double eta_r = RelativeRotativeEfficiency(displacement_t);
  forces.torque_nm /= eta_r;
  forces.kq /= eta_r;
  // Propeller efficiency loss: K_T and K_Q multipliers (seed Fig. 5 "problem on the propeller").
  forces.thrust_n *= faults.thrust_coefficient_factor;
  forces.torque_nm *= faults.torque_coefficient_factor;
  forces.kt *= faults.thrust_coefficient_factor;
  forces.kq *= faults.torque_coefficient_factor;
  return forces;
}

void PropulsionPlant::Derivative(const PlantState& x, const PlantInput& input,
                                 const PlantFaultValues& faults, double /*time_s*/,
                                 PlantState* dxdt) const {
  const double pitch = x[kPitchRatioState];
  const double n = x[kShaftSpeedState];
  const double q_eng = x[kEngineTorqueState];
  const double u = x[kShipSpeedState];
  const HullTerms hull = ship_.Terms(u, input.displacement_t);
  // Seed eq. 12: V_a = (1 - w) U.
  PropellerForces prop = propeller_->Evaluate(n, (1.0 - hull.wake_fraction) * u, pitch);
  prop.thrust_n *= faults.thrust_coefficient_factor;
  prop.torque_nm *= faults.torque_coefficient_factor / RelativeRotativeEfficiency(input.displacement_t);
  (*dxdt)[kPitchRatioState] =
      actuator_.PitchRate(pitch, input.pitch_control_per_s, faults.pitch_leak_rate_per_s);
  (*dxdt)[kShaftSpeedState] = shaft_.Acceleration(n, q_eng, prop.torque_nm);
  (*dxdt)[kEngineTorqueState] =
      engine_.TorqueRate(q_eng, input.fuel_index, faults.diesel_gain_change);
  (*dxdt)[kShipSpeedState] =
      ship_.Acceleration(hull, input.displacement_t, prop.thrust_n, input.external_force_n,
                         faults.added_resistance_fraction);
}

PlantOutputs PropulsionPlant::Outputs(const PlantState& x, const PlantInput& input,
                                      const PlantFaultValues& faults) const {
  PlantOutputs o;
  o.pitch_ratio = x[kPitchRatioState];
  o.shaft_speed_rps = x[kShaftSpeedState];
  o.engine_torque_nm = x[kEngineTorqueState];
  o.ship_speed_mps = x[kShipSpeedState];
  o.fuel_index = input.fuel_index;
  const double delta = input.displacement_t;
  const PropellerForces prop =
      PropellerAt(o.shaft_speed_rps, o.ship_speed_mps, o.pitch_ratio, delta, faults);
  o.engine_speed_rps = shaft_.EngineSpeed(o.shaft_speed_rps);
  o.torque_limit_nm = engine_.TorqueLimit(o.engine_speed_rps);
  o.shaft_torque_nm = shaft_.ShaftTorque(o.engine_torque_nm);
  o.friction_torque_nm = shaft_.FrictionTorque(o.shaft_speed_rps);
  o.propeller_torque_nm = prop.torque_nm;
  o.propeller_thrust_n = prop.thrust_n;
  o.total_thrust_n = propeller_count() * prop.thrust_n;
  o.advance_ratio = prop.advance_ratio;
  o.propeller_extrapolated = prop.extrapolated;
  o.wake_fraction = ship_.WakeFraction(o.ship_speed_mps, delta);
  o.thrust_deduction = ship_.ThrustDeduction(o.ship_speed_mps, delta);
  o.advance_speed_mps = (1.0 - o.wake_fraction) * o.ship_speed_mps;
  o.hull_resistance_n = ship_.Resistance(o.ship_speed_mps, delta, faults.added_resistance_fraction);
  o.effective_power_w = o.hull_resistance_n * o.ship_speed_mps;  // Table 2: P_E = R u
  o.brake_power_w = engine_.BrakePower(o.engine_torque_nm, o.engine_speed_rps);
  o.total_brake_power_w = propeller_count() * o.brake_power_w;
  o.mean_effective_pressure_pa = engine_.MeanEffectivePressure(o.brake_power_w, o.engine_speed_rps);
  o.fuel_flow_kgps = engine_.FuelFlow(o.brake_power_w, o.engine_speed_rps, faults.diesel_gain_change);
  o.total_fuel_flow_kgps = propeller_count() * o.fuel_flow_kgps;
  return o;
}

void PropulsionPlant::Project(PlantState* x) const {
  (*x)[kPitchRatioState] = actuator_.ClampPitch((*x)[kPitchRatioState]);
}

double PropulsionPlant::NetForce(const PropellerForces& prop, double ship_speed_mps,
                                 double displacement_t, const PlantFaultValues& faults) const {
  // Seed eq. 15 at du/dt = 0 without T_ext: N (1 - t) T - R(u).
  const double t = ship_.ThrustDeduction(ship_speed_mps, displacement_t);
  return (1.0 - t) * propeller_count() * prop.thrust_n -
         ship_.Resistance(ship_speed_mps, displacement_t, faults.added_resistance_fraction);
}

double PropulsionPlant::SteadyNetForce(double shaft_speed_rps, double pitch_ratio,
                                       double ship_speed_mps, double displacement_t,
                                       const PlantFaultValues& faults) const {
  return NetForce(PropellerAt(shaft_speed_rps, ship_speed_mps, pitch_ratio, displacement_t, faults),
                  ship_speed_mps, displacement_t, faults);
}

PropulsionPlant::PitchSearch PropulsionPlant::PitchSearchAt(double shaft_speed_rps,
                                                          double ship_speed_mps,
                                                          double displacement_t,
                                                          const PlantFaultValues& faults) const {
  // The factors of NetForce(PropellerAt(...)) that do not depend on the pitch, each computed
  // as there (the same operations in the same order).
  PitchSearch s;
  s.propeller_ = propeller_.get();
  s.shaft_speed_rps_ = shaft_speed_rps;
  s.advance_speed_mps_ = ship_.AdvanceSpeed(ship_speed_mps, displacement_t);
  s.thrust_factor_ = faults.thrust_coefficient_factor;
  s.thrust_share_ = (1.0 - ship_.ThrustDeduction(ship_speed_mps, displacement_t)) * propeller_count();
  s.resistance_n_ =
      ship_.Resistance(ship_speed_mps, displacement_t, faults.added_resistance_fraction);
  return s;
}

double PropulsionPlant::PitchSearch::NetForce(double pitch_ratio) const {
  const double thrust_n =
      propeller_->Evaluate(shaft_speed_rps_, advance_speed_mps_, pitch_ratio).thrust_n *
      thrust_factor_;
  return thrust_share_ * thrust_n - resistance_n_;
}

PropulsionPlant::SteadyPoint PropulsionPlant::Steady(double shaft_speed_rps, double pitch_ratio,
                                                     double ship_speed_mps, double displacement_t,
                                                     const PlantFaultValues& faults) const {
  SteadyPoint s;
  const PropellerForces prop =
      PropellerAt(shaft_speed_rps, ship_speed_mps, pitch_ratio, displacement_t, faults);
  s.net_force_n = NetForce(prop, ship_speed_mps, displacement_t, faults);
  // Seed eq. 9 at dn/dt = 0: i Q_eng = Q_prop + Q_f.
  s.engine_torque_nm =
      (prop.torque_nm + shaft_.FrictionTorque(shaft_speed_rps)) / shaft_.parameters().gear_ratio;
  PlantState x;
  x << pitch_ratio, shaft_speed_rps, s.engine_torque_nm, ship_speed_mps;
  PlantInput input;
  input.displacement_t = displacement_t;
  // Seed eq. 8 at steady state: Q = K_y (1 + dK_y) Y.
  input.fuel_index = s.engine_torque_nm / (engine_.torque_gain_nm() * (1.0 + faults.diesel_gain_change));
  s.outputs = Outputs(x, input, faults);
  return s;
}

}  // namespace propsense::plant
