#include "propsense/plant/propulsion/propulsion_plant.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "propsense/plant/simulation/integrator.h"
#include "propsense/plant/simulation/ship_config.h"
#include "plant/test_fixtures.h"

// Counts heap allocations in this test binary (plant_tests), to show the hot path has none.
// The replacements are kept out of line: inlined into gtest's `new TestClass` GCC pairs the
// malloc/free inside them with new/delete and warns (-Wmismatched-new-delete) at -O2.
// Not under AddressSanitizer: its allocator owns every new/delete variant, and a partial
// replacement mixes the two allocators (alloc-dealloc-mismatch); the Release run proves it.
#if !defined(__SANITIZE_ADDRESS__)
#define PROPSENSE_COUNT_ALLOCATIONS 1
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
[[gnu::noinline]] void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif  // !__SANITIZE_ADDRESS__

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

// The searches (trim, optimiser) use SteadyNetForce and PitchSearch in place of
// Steady(...).net_force_n; the
// simulated runs stay bit for bit the same only if the two are the same number, and the value
// is the force balance of the outputs (thrust (1 - t) N - R).
TEST(PropulsionPlant, SteadyNetForceAndPitchSearchAreExactlyTheSteadyPointsNetForce) {
  const PropulsionPlant plant = testing::FerryTestPlant();
  PlantFaultValues faulty;
  faulty.added_resistance_fraction = 0.2;
  faulty.thrust_coefficient_factor = 0.92;
  faulty.torque_coefficient_factor = 1.04;
  for (const PlantFaultValues& faults : {PlantFaultValues{}, faulty}) {
    for (double n : {0.0, 0.7, 2.0, 2.6}) {
      for (double pitch : {0.0, 0.3, 0.8, 1.3}) {
        for (double u : {0.0, 3.0, 8.5, 11.0}) {
          const PropulsionPlant::SteadyPoint s = plant.Steady(n, pitch, u, 23500.0, faults);
          EXPECT_EQ(plant.SteadyNetForce(n, pitch, u, 23500.0, faults), s.net_force_n)
              << n << " " << pitch << " " << u;
          EXPECT_EQ(plant.PitchSearchAt(n, u, 23500.0, faults).NetForce(pitch), s.net_force_n)
              << n << " " << pitch << " " << u;
          const PlantOutputs& o = s.outputs;
          EXPECT_NEAR(s.net_force_n,
                      o.total_thrust_n * (1.0 - o.thrust_deduction) - o.hull_resistance_n,
                      1e-9 * (std::abs(o.hull_resistance_n) + std::abs(o.total_thrust_n)) + 1e-9);
        }
      }
    }
  }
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

TEST(PropulsionPlant, RightHandSideAndRk4StepAllocateNothing) {
#if !defined(PROPSENSE_COUNT_ALLOCATIONS)
  GTEST_SKIP() << "allocation counting is not available under AddressSanitizer";
#else
  // The ferry as the simulator builds it: B-series propeller, per-run hull table.
  const ShipConfig c =
      LoadShipConfig(std::string(PROPSENSE_SOURCE_DIR) + "/datasets/ships/ferry.json");
  const std::unique_ptr<Ship> ship = BuildShip(c, 23500.0);
  const PropulsionPlant& plant = ship->plant;
  PlantState x;
  x << 1.0, 2.0, 100e3, 9.0;
  PlantInput input;
  input.displacement_t = 23500.0;
  input.fuel_index = 0.7;
  PlantFaultValues faults;
  faults.added_resistance_fraction = 0.1;
  RungeKutta4<PlantState> rk4;
  auto system = [&](const PlantState& s, double t, PlantState* d) {
    plant.Derivative(s, input, faults, t, d);
  };
  const long before = g_allocations.load();
  double checksum = 0.0;
  for (int i = 0; i < 1000; ++i) {
    rk4.DoStep(system, &x, 0.05 * i, 0.05);
    plant.Project(&x);
    checksum += plant.Outputs(x, input, faults).total_fuel_flow_kgps;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(checksum));
  // The counter does see allocations.
  const long probe = g_allocations.load();
  auto text = std::make_unique<std::string>(200, 'x');
  EXPECT_GT(g_allocations.load(), probe);
  EXPECT_EQ(text->size(), 200u);
#endif
}

}  // namespace
}  // namespace propsense::plant
