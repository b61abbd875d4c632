#pragma once
// The propulsion plant (seed Fig. 1, lower level): pitch actuator, diesel engine, shaft,
// propeller and ship speed as one pure right-hand side Derivative(x, input, faults, t) with no
// hidden state (design.md). Controllers are discrete-time and live outside (simulator.h).
//
// Twin screw: the ferry's two shaft lines are identical and driven identically, so the plant
// integrates ONE line (pitch, shaft speed, engine torque) and multiplies its thrust by
// ShipMotionParameters::propeller_count in the surge equation. Per-engine quantities (torque,
// brake power, fuel flow) are per line; `total_*` outputs are summed over the lines.
#include <memory>

#include <Eigen/Core>

#include "propsense/plant/machinery/diesel_engine.h"
#include "propsense/plant/propulsion/faults.h"
#include "propsense/plant/hydrodynamics/open_water.h"
#include "propsense/plant/machinery/pitch_actuator.h"
#include "propsense/plant/machinery/shaft.h"
#include "propsense/plant/hydrodynamics/ship_motion.h"
#include "propsense/plant/schedule.h"

namespace propsense::plant {

// State: pitch ratio P/D, propeller shaft speed [rev/s], engine torque [N m], ship speed [m/s].
inline constexpr int kPlantStateSize = 4;
using PlantState = Eigen::Matrix<double, kPlantStateSize, 1>;
enum PlantStateIndex : int {
  kPitchRatioState = 0,
  kShaftSpeedState = 1,
  kEngineTorqueState = 2,
  kShipSpeedState = 3,
};

struct PlantInput {
  double pitch_control_per_s = 0.0;  // u_theta from the pitch controller (held between samples)
  double fuel_index = 0.0;           // Y from the governor (held between samples)
  double displacement_t = 0.0;       // loading condition of the run
  double external_force_n = 0.0;     // T_ext (wind, waves), positive ahead
};

// Everything the plant can tell about one instant (true values, no noise).
struct PlantOutputs {
  double pitch_ratio = 0.0;
  double shaft_speed_rps = 0.0;
  double engine_speed_rps = 0.0;
  double engine_torque_nm = 0.0;
  double torque_limit_nm = 0.0;          // engine torque limit at the current speed
  double shaft_torque_nm = 0.0;          // i Q_eng, into the propeller shaft
  double friction_torque_nm = 0.0;
  double propeller_torque_nm = 0.0;      // per propeller
  double propeller_thrust_n = 0.0;       // per propeller
  double total_thrust_n = 0.0;           // N T
  double advance_speed_mps = 0.0;
  double advance_ratio = 0.0;
  double wake_fraction = 0.0;
  double thrust_deduction = 0.0;
  double ship_speed_mps = 0.0;
  double hull_resistance_n = 0.0;        // including added resistance
  double effective_power_w = 0.0;        // P_E = R u (Table 2)
  double brake_power_w = 0.0;            // per engine
  double total_brake_power_w = 0.0;
  double mean_effective_pressure_pa = 0.0;
  double fuel_flow_kgps = 0.0;           // per engine
  double total_fuel_flow_kgps = 0.0;
  double fuel_index = 0.0;
  bool propeller_extrapolated = false;
};

class PropulsionPlant {
 public:
  // Throws InputError when the propeller is null or its diameter is not positive.
  PropulsionPlant(PitchActuator actuator, DieselEngine engine, Shaft shaft, ShipMotion ship,
                  std::shared_ptr<const PropellerModel> propeller);

  const PitchActuator& actuator() const { return actuator_; }
  const DieselEngine& engine() const { return engine_; }
  const Shaft& shaft() const { return shaft_; }
  const ShipMotion& ship() const { return ship_; }
  const PropellerModel& propeller() const { return *propeller_; }
  // Relative rotative efficiency eta_R against displacement (x [t], y): the propeller torque
  // behind the hull is Q_open / eta_R. Empty (the default) = 1, as for component models
  // identified from the ship's own data, which contain it.
  void set_relative_rotative_efficiency(PiecewiseLinear eta_r_by_displacement);
  double RelativeRotativeEfficiency(double displacement_t) const {
    return eta_r_.x.empty() ? 1.0 : eta_r_.Evaluate(displacement_t);
  }
  int propeller_count() const { return ship_.parameters().propeller_count; }

  // dx/dt at (x, input, faults, t). Pure: no state, no allocation. (t is unused by the
  // present components; every time dependence comes through input and faults.)
  void Derivative(const PlantState& x, const PlantInput& input, const PlantFaultValues& faults,
                  double time_s, PlantState* dxdt) const;
  // True outputs at (x, input, faults).
  PlantOutputs Outputs(const PlantState& x, const PlantInput& input,
                       const PlantFaultValues& faults) const;
  // Position limits of the blades (seed eq. 2), applied after each integration step.
  void Project(PlantState* x) const;

  // Propeller forces of one propeller with the efficiency-loss faults applied.
  PropellerForces PropellerAt(double shaft_speed_rps, double ship_speed_mps,
                              double pitch_ratio, double displacement_t,
                              const PlantFaultValues& faults) const;
  // Steady state at fixed (n, P/D, u): net surge force N (1-t) T - R [N] and the engine torque
  // that holds the shaft speed (Q_prop + Q_f) / i; outputs filled as for that torque.
  struct SteadyPoint {
    double net_force_n = 0.0;
    double engine_torque_nm = 0.0;
    PlantOutputs outputs;
  };
  SteadyPoint Steady(double shaft_speed_rps, double pitch_ratio, double ship_speed_mps,
                     double displacement_t, const PlantFaultValues& faults) const;
  // Steady(...).net_force_n alone (the same value), without the outputs: for searches on the
  // thrust balance (the trim's bisection on speed, the optimiser's on pitch), where the
  // outputs would cost a second propeller evaluation per step.
  double SteadyNetForce(double shaft_speed_rps, double pitch_ratio, double ship_speed_mps,
                        double displacement_t, const PlantFaultValues& faults) const;
  // The same net force at fixed (n, u) as a function of the pitch, for a search on pitch (the
  // optimiser's thrust-balancing bisection): w, t and R are evaluated once, then one propeller
  // evaluation per pitch. NetForce(pitch) == SteadyNetForce(n, pitch, u, ...) bit for bit.
  class PitchSearch {
   public:
    double NetForce(double pitch_ratio) const;

   private:
    friend class PropulsionPlant;
    const PropellerModel* propeller_ = nullptr;
    double shaft_speed_rps_ = 0.0, advance_speed_mps_ = 0.0, thrust_factor_ = 1.0;
    double thrust_share_ = 0.0;  // (1 - t) N
    double resistance_n_ = 0.0;  // R (1 + added resistance)
  };
  PitchSearch PitchSearchAt(double shaft_speed_rps, double ship_speed_mps, double displacement_t,
                            const PlantFaultValues& faults) const;

 private:
  // N (1 - t) T - R at ship speed u for one propeller's forces (Steady's net force).
  double NetForce(const PropellerForces& prop, double ship_speed_mps, double displacement_t,
                  const PlantFaultValues& faults) const;
  PitchActuator actuator_;
  DieselEngine engine_;
  Shaft shaft_;
  ShipMotion ship_;
  std::shared_ptr<const PropellerModel> propeller_;
  PiecewiseLinear eta_r_;
};

}  // namespace propsense::plant
