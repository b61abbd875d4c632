#include "propsense/plant/simulation/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "propsense/train/csv.h"
#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

ShipConfig Ferry() {
  return LoadShipConfig(std::string(PROPSENSE_SOURCE_DIR) + "/datasets/ships/ferry.json");
}

Scenario Base(CombinatorMode mode, double command, double displacement_t, double duration_s) {
  Scenario s;
  s.name = "test";
  s.source_file = "test.json";
  s.mode = mode;
  s.command.initial_value = command;
  s.displacement_t = displacement_t;
  s.seed = 5;
  s.duration_s = duration_s;
  s.step_s = 0.05;
  s.log_period_s = 1.0;
  return s;
}

double Final(const SimulationReport& r, const std::string& column) {
  for (const ColumnSummary& c : r.columns) {
    if (c.name == column) return c.final;
  }
  ADD_FAILURE() << "no column " << column;
  return 0.0;
}

// Mean of a logged column over [from_s, to_s].
double Mean(const SimulationReport& r, const std::string& column, double from_s, double to_s) {
  const auto t = r.log.Column("time_s");
  const auto v = r.log.Column(column);
  double sum = 0.0;
  int n = 0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (t[i] >= from_s && t[i] <= to_s) {
      sum += v[i];
      ++n;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

TEST(Simulator, FullAheadAtFullLoadIsAboutTenMetresPerSecondInsideTheEnvelope) {
  const ShipConfig c = Ferry();
  const std::unique_ptr<Ship> ship = BuildShip(c);
  for (CombinatorMode mode : {CombinatorMode::kManoeuvring, CombinatorMode::kEconomy}) {
    const SteadyState s = SteadyStateAtHandle(*ship, c, mode, 1.0, 23500.0);
    EXPECT_GT(s.point.outputs.ship_speed_mps, 9.5);
    EXPECT_LT(s.point.outputs.ship_speed_mps, 10.5);
    EXPECT_TRUE(s.within_envelope);
    EXPECT_LT(s.point.outputs.brake_power_w, c.engine.rated_power_w);
  }
}

TEST(Simulator, SteadySpeedRisesWithHandleAndBallastIsFasterAtFullAhead) {
  const ShipConfig c = Ferry();
  const std::unique_ptr<Ship> ship = BuildShip(c);
  for (CombinatorMode mode : {CombinatorMode::kManoeuvring, CombinatorMode::kEconomy}) {
    for (double delta : {16500.0, 23500.0}) {
      double previous = -1.0;
      for (int i = 0; i <= 10; ++i) {
        const SteadyState s = SteadyStateAtHandle(*ship, c, mode, 0.1 * i, delta);
        EXPECT_GT(s.point.outputs.ship_speed_mps, previous) << ToString(mode) << " " << delta;
        EXPECT_TRUE(s.within_envelope) << ToString(mode) << " " << delta << " h " << 0.1 * i;
        previous = s.point.outputs.ship_speed_mps;
      }
    }
  }
  const SteadyState ballast = SteadyStateAtHandle(*ship, c, CombinatorMode::kManoeuvring, 1.0, 16500.0);
  const SteadyState full = SteadyStateAtHandle(*ship, c, CombinatorMode::kManoeuvring, 1.0, 23500.0);
  EXPECT_GT(ballast.point.outputs.ship_speed_mps, full.point.outputs.ship_speed_mps);
  EXPECT_LT(ballast.point.outputs.brake_power_w, full.point.outputs.brake_power_w);
}

TEST(Simulator, ReportFlagsAPropellerTipNearTheSurface) {
  ShipConfig c = Ferry();
  // T_A - h_shaft - D/2 = 5.8 - 2.75 - 2.5 in ballast: above the ship's 0.5 m limit.
  SimulationOptions quiet;
  quiet.record_log = false;
  const SimulationReport ballast = Simulate(c, Base(CombinatorMode::kManoeuvring, 0.5, 16500.0, 1.0), quiet);
  EXPECT_NEAR(ballast.propeller_tip_immersion_m, 0.55, 1e-9);
  EXPECT_FALSE(ballast.propeller_tip_immersion_low);
  EXPECT_NE(ballast.ToJson().find("\"propeller_tip_immersion_low\":false"), std::string::npos);
  c.min_tip_immersion_m = 0.6;
  const SimulationReport flagged = Simulate(c, Base(CombinatorMode::kManoeuvring, 0.5, 16500.0, 1.0), quiet);
  EXPECT_TRUE(flagged.propeller_tip_immersion_low);
  EXPECT_NE(flagged.ToText().find("LOW"), std::string::npos);
  const SimulationReport full = Simulate(c, Base(CombinatorMode::kManoeuvring, 0.5, 23500.0, 1.0), quiet);
  EXPECT_NEAR(full.propeller_tip_immersion_m, 1.75, 1e-9);
  EXPECT_FALSE(full.propeller_tip_immersion_low);
}

TEST(Simulator, TrimmedStartBalancesThrustResistanceAndShaftTorques) {
  const SimulationReport r =
      Simulate(Ferry(), Base(CombinatorMode::kManoeuvring, 0.8, 20000.0, 1.0), {});
  const PlantOutputs& o = r.initial;
  // thrust (1 - t) = R and Q_eng i = Q_prop + Q_f at the steady state.
  EXPECT_NEAR(o.total_thrust_n * (1.0 - o.thrust_deduction), o.hull_resistance_n,
              1e-6 * o.hull_resistance_n);
  EXPECT_NEAR(o.shaft_torque_nm, o.propeller_torque_nm + o.friction_torque_nm,
              1e-9 * o.shaft_torque_nm);
}

TEST(Simulator, RunWithoutNoiseStaysAtItsSteadyState) {
  ShipConfig c = Ferry();
  c.sensors.noise_std.fill(0.0);
  const SimulationReport r = Simulate(c, Base(CombinatorMode::kEconomy, 0.7, 23500.0, 300.0), {});
  EXPECT_NEAR(r.final.ship_speed_mps, r.initial.ship_speed_mps, 1e-6);
  EXPECT_NEAR(r.final.shaft_speed_rps, r.initial.shaft_speed_rps, 1e-6);
  EXPECT_TRUE(r.final_steady);
}

TEST(Simulator, HandleStepUpAcceleratesTheShipToTheNewSteadyState) {
  ShipConfig c = Ferry();
  c.sensors.noise_std.fill(0.0);
  Scenario s = Base(CombinatorMode::kManoeuvring, 0.6, 23500.0, 1500.0);
  s.command.events.push_back({50.0, 0.9, 0.0});
  const SimulationReport r = Simulate(c, s, {});
  const std::unique_ptr<Ship> ship = BuildShip(c);
  const SteadyState target = SteadyStateAtHandle(*ship, c, CombinatorMode::kManoeuvring, 0.9, 23500.0);
  EXPECT_GT(r.final.ship_speed_mps, r.initial.ship_speed_mps + 1.0);
  EXPECT_NEAR(r.final.ship_speed_mps, target.point.outputs.ship_speed_mps, 0.01);
  EXPECT_NEAR(r.final.pitch_ratio, target.setpoints.pitch_ratio, 1e-3);
  // Speed rises monotonically after the step (first-order-like surge dynamics).
  EXPECT_LT(Mean(r, "state_ship_speed_mps", 100, 110), Mean(r, "state_ship_speed_mps", 300, 310));
}

TEST(Simulator, SetSpeedModeReachesTheDemandedSpeedInBothLoadingConditions) {
  for (double delta : {16500.0, 23500.0}) {
    Scenario s = Base(CombinatorMode::kSetSpeed, 7.0, delta, 900.0);
    s.command.events.push_back({60.0, 9.0, 0.0});
    const SimulationReport r = Simulate(Ferry(), s, {});
    EXPECT_NEAR(r.initial.ship_speed_mps, 7.0, 1e-3);
    EXPECT_NEAR(Mean(r, "state_ship_speed_mps", 800, 900), 9.0, 0.05) << delta;
    EXPECT_LT(r.columns.empty() ? 0.0 : Final(r, "state_ship_speed_mps"), 9.3);
  }
}

TEST(Simulator, EfficiencyModeBurnsLessFuelThanSetSpeedAtTheSameSpeed) {
  Scenario eff = Base(CombinatorMode::kEfficiency, 8.5, 23500.0, 600.0);
  Scenario set = Base(CombinatorMode::kSetSpeed, 8.5, 23500.0, 600.0);
  const SimulationReport a = Simulate(Ferry(), eff, {});
  const SimulationReport b = Simulate(Ferry(), set, {});
  EXPECT_NEAR(Mean(a, "state_ship_speed_mps", 300, 600), 8.5, 0.1);
  EXPECT_LT(Mean(a, "true_fuel_flow_kgps", 300, 600), Mean(b, "true_fuel_flow_kgps", 300, 600));
}

TEST(Simulator, GovernorSaturationWithAntiWindupRecoversFasterThanWithout) {
  // Full ahead with a weak engine saturates the fuel index; the recovery after the handle is
  // pulled back is compared with and without the anti-windup gain.
  auto recovery_s = [](double anti_windup) {
    ShipConfig c = Ferry();
    c.sensors.noise_std.fill(0.0);
    c.governor.anti_windup_gain_rps = anti_windup;
    c.overload_control.load_threshold = 1.0;  // off: the fuel index can never exceed its limit
    Scenario s = Base(CombinatorMode::kManoeuvring, 0.7, 23500.0, 400.0);
    s.command.events.push_back({20.0, 1.0, 0.0});
    s.command.events.push_back({200.0, 0.7, 0.0});
    FaultSpec f;
    f.kind = FaultKind::kDieselGainChange;
    f.onset_s = 10.0;
    f.magnitude = -0.4;
    s.faults.push_back(f);
    s.log_period_s = 0.1;
    const SimulationReport r = Simulate(c, s, {});
    const auto t = r.log.Column("time_s");
    const auto y = r.log.Column("fuel_index_command");
    double saturated_until = 200.0;
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      if (t[i] >= 200.0 && y[i] >= 0.9 * (1.0 / 1.1)) saturated_until = t[i];
    }
    return saturated_until - 200.0;
  };
  const double with = recovery_s(1.0);
  const double without = recovery_s(0.0);
  // With anti-windup the fuel index leaves the limit within the pitch travel time (the pitch
  // needs about 5 s to come back); without it the wound-up integrator holds it far longer.
  EXPECT_LT(with, 6.0);
  EXPECT_GT(without, 3.0 * with + 10.0);
  std::printf("recovery after saturation: %.1f s with anti-windup, %.1f s without\n", with, without);
}

// ---- faults: direction of effect, against the same run without the fault ----

struct FaultRun {
  SimulationReport healthy, faulty;
};

FaultRun RunWithFault(const FaultSpec& fault, CombinatorMode mode = CombinatorMode::kManoeuvring,
                      double command = 0.8) {
  ShipConfig c = Ferry();
  Scenario s = Base(mode, command, 23500.0, 700.0);
  FaultRun run{Simulate(c, s, {}), {}};
  s.faults.push_back(fault);
  run.faulty = Simulate(c, s, {});
  return run;
}

FaultSpec Fault(FaultKind kind, double magnitude, FaultShape shape = FaultShape::kStep,
                double ramp_s = 0.0) {
  FaultSpec f;
  f.kind = kind;
  f.onset_s = 100.0;
  f.magnitude = magnitude;
  f.shape = shape;
  f.ramp_s = ramp_s;
  return f;
}

TEST(SimulatorFaults, PitchSensorOffsetLowersTheTruePitchByTheOffset) {
  const FaultRun r = RunWithFault(Fault(FaultKind::kPitchSensorOffset, 0.05));
  const double healthy = Mean(r.healthy, "state_pitch_ratio", 500, 700);
  const double faulty = Mean(r.faulty, "state_pitch_ratio", 500, 700);
  EXPECT_NEAR(healthy - faulty, 0.05, 0.005);
  EXPECT_LT(Mean(r.faulty, "state_ship_speed_mps", 500, 700),
            Mean(r.healthy, "state_ship_speed_mps", 500, 700));
  // The measurement still agrees with the reference, which hides the fault from the loop.
  EXPECT_NEAR(Mean(r.faulty, "meas_pitch_ratio", 500, 700), Mean(r.faulty, "pitch_ratio_ref", 500, 700), 0.005);
}

TEST(SimulatorFaults, HydraulicLeakMakesThePitchSagBelowItsReference) {
  const FaultRun r = RunWithFault(Fault(FaultKind::kHydraulicLeak, -0.03, FaultShape::kRamp, 100.0));
  const double sag = Mean(r.faulty, "pitch_ratio_ref", 400, 700) - Mean(r.faulty, "state_pitch_ratio", 400, 700);
  // P control: steady error = leak / k_t = 0.03 P/D.
  EXPECT_NEAR(sag, 0.03, 0.005);
  EXPECT_LT(Mean(r.faulty, "state_ship_speed_mps", 500, 700),
            Mean(r.healthy, "state_ship_speed_mps", 500, 700) - 0.05);
}

TEST(SimulatorFaults, ShaftSpeedSensorOffsetSlowsTheTrueShaft) {
  const FaultRun r = RunWithFault(Fault(FaultKind::kShaftSpeedSensorOffset, 0.05));
  EXPECT_NEAR(Mean(r.healthy, "state_shaft_speed_rps", 500, 700) -
                  Mean(r.faulty, "state_shaft_speed_rps", 500, 700),
              0.05, 0.005);
}

TEST(SimulatorFaults, DieselGainLossRaisesTheFuelIndexForTheSameTorque) {
  const FaultRun r = RunWithFault(Fault(FaultKind::kDieselGainChange, -0.2));
  const double y_healthy = Mean(r.healthy, "fuel_index_command", 500, 700);
  const double y_faulty = Mean(r.faulty, "fuel_index_command", 500, 700);
  EXPECT_NEAR(y_faulty / y_healthy, 1.0 / 0.8, 0.02);
  EXPECT_NEAR(Mean(r.faulty, "state_ship_speed_mps", 500, 700),
              Mean(r.healthy, "state_ship_speed_mps", 500, 700), 0.02);
  EXPECT_GT(Mean(r.faulty, "true_fuel_flow_kgps", 500, 700),
            Mean(r.healthy, "true_fuel_flow_kgps", 500, 700));
}

TEST(SimulatorFaults, AddedResistanceSlowsTheShipAndLoadsTheEngine) {
  const FaultRun r = RunWithFault(Fault(FaultKind::kAddedResistance, 0.2, FaultShape::kRamp, 100.0));
  EXPECT_LT(Mean(r.faulty, "state_ship_speed_mps", 500, 700),
            Mean(r.healthy, "state_ship_speed_mps", 500, 700) - 0.2);
  EXPECT_GT(Mean(r.faulty, "true_brake_power_w", 500, 700),
            Mean(r.healthy, "true_brake_power_w", 500, 700));
}

TEST(SimulatorFaults, PropellerEfficiencyLossCostsSpeedAndPower) {
  const FaultRun thrust = RunWithFault(Fault(FaultKind::kPropellerThrustLoss, 0.08));
  EXPECT_LT(Mean(thrust.faulty, "state_ship_speed_mps", 500, 700),
            Mean(thrust.healthy, "state_ship_speed_mps", 500, 700) - 0.1);
  const FaultRun torque = RunWithFault(Fault(FaultKind::kPropellerTorqueRise, 0.05));
  EXPECT_GT(Mean(torque.faulty, "true_brake_power_w", 500, 700),
            1.03 * Mean(torque.healthy, "true_brake_power_w", 500, 700));
}

TEST(SimulatorFaults, BrakePowerSensorFaultLeavesThePlantUntouched) {
  FaultSpec f = Fault(FaultKind::kSensorDrift, 2000.0);
  f.sensor = SensorId::kBrakePower;
  const FaultRun r = RunWithFault(f);
  // Brake power feeds no controller: every true column is identical, only the measurement lies.
  for (const char* column : {"state_ship_speed_mps", "state_shaft_speed_rps", "true_brake_power_w",
                             "meas_shaft_speed_rps"}) {
    EXPECT_TRUE(r.faulty.log.Column(column).isApprox(r.healthy.log.Column(column), 0.0)) << column;
  }
  const double drift = Mean(r.faulty, "meas_brake_power_w", 690, 700) -
                       Mean(r.faulty, "true_brake_power_w", 690, 700);
  EXPECT_NEAR(drift, 2000.0 * 595.0, 30000.0);
}

// ---- every sensor fault kind on every sensor, onset and clearing (noise-free sensors, so the
// measurement is the truth plus exactly the fault) ----

ShipConfig NoiseFreeFerry() {
  ShipConfig c = Ferry();
  c.sensors.noise_std.fill(0.0);
  return c;
}

// Manoeuvring at handle 0.6 with a step to 0.8 at 150 s, so every true signal moves while a
// fault is active (a stuck sensor must then differ from its truth).
Scenario HandleStep() {
  Scenario s = Base(CombinatorMode::kManoeuvring, 0.6, 23500.0, 400.0);
  s.command.events.push_back({150.0, 0.8, 0.0});
  return s;
}

// A sensor offset on each of the eight sensors, on from 100 s to 300 s: the measurement is the
// truth plus the offset on exactly the logged rows 100 <= t < 300, and the truth itself before
// and after.
TEST(SimulatorFaults, SensorOffsetOnEverySensorShiftsItsMeasurementFromOnsetToEnd) {
  const ShipConfig c = NoiseFreeFerry();
  for (int i = 0; i < kSensorCount; ++i) {
    const SensorId id = static_cast<SensorId>(i);
    const std::string name = ToString(id);
    // At a steady state: the fuel index is the governor's output, which the sensor samples
    // before the governor's update at the same instant and the log after it, so while it moves
    // the logged truth is one governor period ahead of what was measured.
    Scenario s = Base(CombinatorMode::kManoeuvring, 0.6, 23500.0, 400.0);
    FaultSpec f = Fault(FaultKind::kSensorOffset, 0.0);
    f.sensor = id;
    // 5 % of the sensor's value at the start, so the offset is visible on every scale.
    const SimulationReport healthy = Simulate(c, s, {});
    f.magnitude = 0.05 * std::abs(healthy.log.Column("true_" + name)[0]) + 1e-3;
    f.end_s = 300.0;
    s.faults.push_back(f);
    const SimulationReport r = Simulate(c, s, {});
    const auto t = r.log.Column("time_s");
    const auto meas = r.log.Column("meas_" + name);
    const auto truth = r.log.Column("true_" + name);
    int active_rows = 0;
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      const double expected = (t[k] >= 100.0 && t[k] < 300.0) ? f.magnitude : 0.0;
      active_rows += expected != 0.0;
      ASSERT_NEAR(meas[k] - truth[k], expected, 1e-9 * (std::abs(truth[k]) + f.magnitude))
          << name << " at t = " << t[k];
    }
    EXPECT_EQ(active_rows, 200) << name;
    EXPECT_EQ(r.log.Column("faults_active")[99], 0.0) << name;
    EXPECT_EQ(r.log.Column("faults_active")[100], 1.0) << name;
    EXPECT_EQ(r.log.Column("faults_active")[300], 0.0) << name;
  }
}

// A stuck sensor holds the last value it measured before the onset while the truth moves, and
// follows the truth again once the fault clears.
TEST(SimulatorFaults, StuckSensorHoldsItsLastValueUntilTheFaultClears) {
  const ShipConfig c = NoiseFreeFerry();
  for (int i = 0; i < kSensorCount; ++i) {
    const SensorId id = static_cast<SensorId>(i);
    const std::string name = ToString(id);
    Scenario s = HandleStep();
    FaultSpec f = Fault(FaultKind::kSensorStuck, 0.0);
    f.sensor = id;
    f.end_s = 300.0;
    s.faults.push_back(f);
    const SimulationReport r = Simulate(c, s, {});
    const auto t = r.log.Column("time_s");
    const auto meas = r.log.Column("meas_" + name);
    const auto truth = r.log.Column("true_" + name);
    ASSERT_EQ(t[100], 100.0);
    const double held = meas[100];
    // Before the onset the measurement is the truth; the held value is the one sampled last
    // before 100 s (at 99.9 s), within the steady state's drift over 0.9 s of the 99 s row.
    EXPECT_NEAR(meas[99], truth[99], 1e-12 * std::abs(truth[99]) + 1e-15) << name;
    EXPECT_NEAR(held, truth[99], 1e-3 * std::abs(truth[99]) + 1e-9) << name;
    double truth_moved = 0.0;
    for (Eigen::Index k = 100; k < 300; ++k) {
      ASSERT_EQ(meas[k], held) << name << " at t = " << t[k];
      truth_moved = std::max(truth_moved, std::abs(truth[k] - held));
    }
    // The handle step moved the truth away from the held value (the test can see a stuck value).
    EXPECT_GT(truth_moved, 1e-3 * std::abs(held)) << name;
    // Cleared: the measurement is the truth again. The fuel index (the governor's output, see
    // above) still moves after the handle step, so it is the truth within one governor update.
    const double tolerance = id == SensorId::kFuelIndex ? 1e-3 : 1e-12;
    for (Eigen::Index k = 300; k < t.size(); ++k) {
      ASSERT_NEAR(meas[k], truth[k], tolerance * std::abs(truth[k]) + 1e-15) << name << " at t = " << t[k];
    }
    EXPECT_NE(meas[300], held) << name;
  }
}

// A plant fault acts from its onset, not before, and its effect goes when it clears: the run is
// identical to the healthy one on every row before the onset, the diesel gain loss raises the
// fuel index by 1/0.8 while on, and 300 s after it cleared the run is back at the healthy state.
TEST(SimulatorFaults, PlantFaultStartsAtItsOnsetAndItsEffectEndsWhenItClears) {
  const ShipConfig c = Ferry();
  Scenario s = Base(CombinatorMode::kManoeuvring, 0.8, 23500.0, 900.0);
  const SimulationReport healthy = Simulate(c, s, {});
  FaultSpec f = Fault(FaultKind::kDieselGainChange, -0.2);
  f.end_s = 400.0;
  s.faults.push_back(f);
  const SimulationReport faulty = Simulate(c, s, {});
  const Eigen::MatrixXd& a = healthy.log.numeric();
  const Eigen::MatrixXd& b = faulty.log.numeric();
  const Eigen::Index gain_column = faulty.log.NumericIndex("fault_diesel_gain_change");
  for (Eigen::Index k = 0; k < 100; ++k) {
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      ASSERT_EQ(a(k, j), b(k, j)) << "row " << k << " column " << healthy.log.numeric_column_names()[static_cast<std::size_t>(j)];
    }
  }
  EXPECT_EQ(b(99, gain_column), 0.0);
  EXPECT_EQ(b(100, gain_column), -0.2);
  EXPECT_EQ(b(399, gain_column), -0.2);
  EXPECT_EQ(b(400, gain_column), 0.0);
  EXPECT_NEAR(Mean(faulty, "fuel_index_command", 300, 400) / Mean(healthy, "fuel_index_command", 300, 400),
              1.0 / 0.8, 0.02);
  EXPECT_NEAR(Mean(faulty, "fuel_index_command", 700, 900) / Mean(healthy, "fuel_index_command", 700, 900),
              1.0, 0.002);
  EXPECT_NEAR(Mean(faulty, "state_ship_speed_mps", 700, 900), Mean(healthy, "state_ship_speed_mps", 700, 900),
              0.002);
}

// ---- determinism and input checks ----

TEST(Simulator, SameSeedGivesByteIdenticalLogs) {
  Scenario s = Base(CombinatorMode::kSetSpeed, 7.0, 16500.0, 200.0);
  s.command.events.push_back({20.0, 8.0, 0.0});
  const std::string a = train::FormatCsv(Simulate(Ferry(), s, {}).log);
  const std::string b = train::FormatCsv(Simulate(Ferry(), s, {}).log);
  EXPECT_EQ(a, b);
  SimulationOptions other;
  other.seed = 99;
  EXPECT_NE(a, train::FormatCsv(Simulate(Ferry(), s, other).log));
}

TEST(Simulator, PeriodThatIsNotAMultipleOfTheStepIsRejected) {
  Scenario s = Base(CombinatorMode::kManoeuvring, 0.5, 23500.0, 10.0);
  s.step_s = 0.03;
  EXPECT_THROW(Simulate(Ferry(), s, {}), InputError);
}

TEST(Simulator, DisplacementOutsideTheLoadingConditionsIsRejected) {
  EXPECT_THROW(Simulate(Ferry(), Base(CombinatorMode::kManoeuvring, 0.5, 30000.0, 10.0), {}),
               InputError);
}

TEST(SimulationOptions, LogPathWithoutRecordingIsRejected) {
  SimulationOptions o;
  o.record_log = false;
  o.log_path = "x.csv";
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("log_path"), std::string::npos);
  EXPECT_THROW(Simulate(Ferry(), Base(CombinatorMode::kManoeuvring, 0.5, 23500.0, 1.0), o),
               InputError);
}

TEST(Simulator, LogHasUnitsInItsColumnNames) {
  const SimulationReport r =
      Simulate(Ferry(), Base(CombinatorMode::kManoeuvring, 0.5, 23500.0, 5.0), {});
  EXPECT_EQ(r.log.num_rows(), 6);
  for (const char* c : {"time_s", "state_ship_speed_mps", "meas_brake_power_w",
                        "true_mean_effective_pressure_pa", "hull_resistance_n", "fuel_index_command"}) {
    EXPECT_TRUE(r.log.HasColumn(c)) << c;
  }
  EXPECT_GT(r.realtime_factor, 0.0);
}

TEST(Simulator, SteadyStateWithExternalForceBalancesThrustResistanceAndForce) {
  const ShipConfig config = Ferry();
  const std::unique_ptr<Ship> ship = BuildShip(config);
  const Setpoints sp = ship->combinator.FromHandle(CombinatorMode::kEconomy, 0.6);
  const SteadyState calm = SteadyStateAtSetpoints(*ship, config, sp, 20000.0, 0.0);
    const double force = -0.1 * calm.point.outputs.hull_resistance_n;
  const SteadyState windy = SteadyStateAtSetpoints(*ship, config, sp, 20000.0, force);
  const PlantOutputs& o = windy.point.outputs;
  EXPECT_LT(o.ship_speed_mps, calm.point.outputs.ship_speed_mps);
  // Seed eq. 15 at steady state: N (1 - t) T - R + T_ext = 0.
  EXPECT_NEAR((1.0 - o.thrust_deduction) * o.total_thrust_n - o.hull_resistance_n + force, 0.0,
              1e-6 * o.hull_resistance_n);
  EXPECT_GT(o.engine_torque_nm, calm.point.outputs.engine_torque_nm);
}

TEST(Simulator, APrebuiltShipRunsExactlyAsTheConfiguredOne) {
  const ShipConfig config = Ferry();
  const Scenario s = Base(CombinatorMode::kSetSpeed, 7.5, 18000.0, 120.0);
  const SimulationReport configured = Simulate(config, s, SimulationOptions{});
  const std::unique_ptr<Ship> ship = BuildShip(config, s.displacement_t);
  const SimulationReport prebuilt = Simulate(*ship, config, s, SimulationOptions{});
  EXPECT_EQ(prebuilt.log.numeric(), configured.log.numeric());
}

}  // namespace
}  // namespace propsense::plant
