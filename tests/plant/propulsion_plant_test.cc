#include "propsense/plant/propulsion_plant.h"

#include <gtest/gtest.h>

#include "test_fixtures.h"

namespace propsense::plant {
namespace {

// Steady state of the test plant at (n, P/D): ship speed from the thrust balance (bisection).
double BalancedSpeed(const PropulsionPlant& plant, double n, double pitch) {
  double lo = 0.0, hi = 12.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (plant.Steady(n, pitch, mid, 23500.0, {}).net_force_n > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(PropulsionPlant, SteadyStateBalancesForceAndTorque) {
  const PropulsionPlant plant = testing::FerryTestPlant();
  const double n = 2.0, pitch = 1.0;
  const double u = BalancedSpeed(plant, n, pitch);
  const PropulsionPlant::SteadyPoint s = plant.Steady(n, pitch, u, 23500.0, {});
  PlantState x;
  x << pitch, n, s.engine_torque_nm, u;
  PlantInput input;
  input.displacement_t = 23500.0;
  input.fuel_index = s.outputs.fuel_index;
  input.pitch_control_per_s = 0.0;
  PlantState dxdt;
  plant.Derivative(x, input, {}, 0.0, &dxdt);
  EXPECT_NEAR(dxdt[kPitchRatioState], 0.0, 1e-12);
  EXPECT_NEAR(dxdt[kShaftSpeedState], 0.0, 1e-12);
  EXPECT_NEAR(dxdt[kEngineTorqueState], 0.0, 1e-6);
  EXPECT_NEAR(dxdt[kShipSpeedState], 0.0, 1e-9);
  const PlantOutputs o = plant.Outputs(x, input, {});
  // thrust (1 - t) = R and Q_eng i = Q_prop + Q_f.
  EXPECT_NEAR(o.total_thrust_n * (1.0 - o.thrust_deduction), o.hull_resistance_n,
              1e-6 * o.hull_resistance_n);
  EXPECT_NEAR(o.shaft_torque_nm, o.propeller_torque_nm + o.friction_torque_nm,
              1e-9 * o.shaft_torque_nm);
}

TEST(PropulsionPlant, MoreFuelAcceleratesShaftAndMorePitchAcceleratesShip) {
  const PropulsionPlant plant = testing::FerryTestPlant();
  const double u = BalancedSpeed(plant, 2.0, 1.0);
  const PropulsionPlant::SteadyPoint s = plant.Steady(2.0, 1.0, u, 23500.0, {});
  PlantState x;
  x << 1.0, 2.0, s.engine_torque_nm, u;
  PlantInput input;
  input.displacement_t = 23500.0;
  input.fuel_index = 1.2 * s.outputs.fuel_index;
  PlantState d;
  plant.Derivative(x, input, {}, 0.0, &d);
  EXPECT_GT(d[kEngineTorqueState], 0.0);
  PlantState x2 = x;
  x2[kEngineTorqueState] *= 1.1;
  plant.Derivative(x2, input, {}, 0.0, &d);
  EXPECT_GT(d[kShaftSpeedState], 0.0);
  PlantState x3 = x;
  x3[kPitchRatioState] = 1.1;
  plant.Derivative(x3, input, {}, 0.0, &d);
  EXPECT_GT(d[kShipSpeedState], 0.0);
  EXPECT_LT(d[kShaftSpeedState], 0.0);  // more pitch loads the shaft
}

TEST(PropulsionPlant, PlantFaultsActInTheirDirection) {
  const PropulsionPlant plant = testing::FerryTestPlant();
  const double u = BalancedSpeed(plant, 2.0, 1.0);
  const PropulsionPlant::SteadyPoint s = plant.Steady(2.0, 1.0, u, 23500.0, {});
  PlantState x;
  x << 1.0, 2.0, s.engine_torque_nm, u;
  PlantInput input;
  input.displacement_t = 23500.0;
  input.fuel_index = s.outputs.fuel_index;
  PlantState d;
  PlantFaultValues f;
  f.pitch_leak_rate_per_s = -0.01;
  plant.Derivative(x, input, f, 0.0, &d);
  EXPECT_DOUBLE_EQ(d[kPitchRatioState], -0.01);
  f = {};
  f.diesel_gain_change = -0.2;
  plant.Derivative(x, input, f, 0.0, &d);
  EXPECT_LT(d[kEngineTorqueState], 0.0);
  f = {};
  f.added_resistance_fraction = 0.2;
  plant.Derivative(x, input, f, 0.0, &d);
  EXPECT_LT(d[kShipSpeedState], 0.0);
  f = {};
  f.thrust_coefficient_factor = 0.9;
  plant.Derivative(x, input, f, 0.0, &d);
  EXPECT_LT(d[kShipSpeedState], 0.0);
  f = {};
  f.torque_coefficient_factor = 1.1;
  plant.Derivative(x, input, f, 0.0, &d);
  EXPECT_LT(d[kShaftSpeedState], 0.0);
}

TEST(PropulsionPlant, OutputsAreConsistent) {
  const PropulsionPlant plant = testing::FerryTestPlant();
  PlantState x;
  x << 1.0, 2.0, 100e3, 9.0;
  PlantInput input;
  input.displacement_t = 23500.0;
  input.fuel_index = 0.7;
  const PlantOutputs o = plant.Outputs(x, input, {});
  EXPECT_DOUBLE_EQ(o.engine_speed_rps, 8.0);
  EXPECT_NEAR(o.brake_power_w, 2.0 * 3.14159265358979 * 8.0 * 100e3, 1.0);
  EXPECT_DOUBLE_EQ(o.total_brake_power_w, 2.0 * o.brake_power_w);
  EXPECT_NEAR(o.mean_effective_pressure_pa * plant.engine().mep_constant_m3() * 8.0,
              o.brake_power_w, 1e-6 * o.brake_power_w);
  EXPECT_NEAR(o.effective_power_w, o.hull_resistance_n * 9.0, 1e-6);
  PlantState beyond = x;
  beyond[kPitchRatioState] = 1.6;
  plant.Project(&beyond);
  EXPECT_DOUBLE_EQ(beyond[kPitchRatioState], 1.4);
}

}  // namespace
}  // namespace propsense::plant
