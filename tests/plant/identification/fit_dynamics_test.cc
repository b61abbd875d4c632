// Output-error dynamics fit: a manoeuvre simulated with plant-sim's PropulsionPlant (the
// simulator's own right-hand side) and known parameters, then identified from its measured
// channels starting away from the truth.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "propsense/plant/identification/fit.h"
#include "propsense/plant/simulation/integrator.h"
#include "propsense/plant/propulsion/propulsion_plant.h"
#include "propsense/train/csv.h"
#include "propsense/train/error.h"
#include "plant/test_fixtures.h"

namespace propsense::plant {
namespace {

constexpr double kTwoPi = 6.283185307179586;

double FuelIndex(double t) {
  return 0.62 + 0.08 * std::sin(kTwoPi * t / 40.0) + 0.04 * std::sin(kTwoPi * t / 3.1) +
         0.02 * std::sin(kTwoPi * t / 0.9);
}
double PitchReference(double t) {
  return 1.0 + 0.15 * std::sin(kTwoPi * t / 60.0) + 0.03 * std::sin(kTwoPi * t / 7.0);
}

// Simulates `duration_s` with RK4 at 5 ms and logs every 20 ms in the simulate-log layout.
train::Table SimulateManoeuvre(double duration_s, double torque_noise_nm = 0.0,
                               double speed_noise_rps = 0.0, std::uint64_t seed = 1) {
  const PropulsionPlant plant = testing::FerryTestPlant();
  const double displacement = 23500.0;
  PlantState x;
  x << 1.0, 1.8, plant.engine().torque_gain_nm() * FuelIndex(0.0), 7.5;
  const PlantFaultValues faults{};
  RungeKutta4<PlantState> stepper;
  const double h = 0.005;
  const int per_log = 4;
  const int samples = static_cast<int>(duration_s / (h * per_log)) + 1;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::MatrixXd v(samples, 8);
  double t = 0.0;
  for (int k = 0; k < samples; ++k) {
    v.row(k) << t, FuelIndex(t),
        plant.shaft().ShaftTorque(x[kEngineTorqueState]) + torque_noise_nm * noise(rng),
        x[kShaftSpeedState] + speed_noise_rps * noise(rng), x[kPitchRatioState],
        x[kShipSpeedState], displacement, 0.0;
    for (int s = 0; s < per_log; ++s) {
      auto rhs = [&](const PlantState& y, double time, PlantState* dydt) {
        PlantInput input;
        input.fuel_index = FuelIndex(time);
        input.pitch_control_per_s = 1.0 * (PitchReference(time) - y[kPitchRatioState]);
        input.displacement_t = displacement;
        plant.Derivative(y, input, faults, time, dydt);
      };
      stepper.DoStep(rhs, &x, t, h);
      t += h;
    }
  }
  return train::Table({"time_s", "meas_fuel_index", "meas_shaft_torque_nm", "meas_shaft_speed_rps",
                       "meas_pitch_ratio", "meas_ship_speed_mps", "displacement_t",
                       "external_force_n"},
                      v);
}

// Templates with the fitted fields moved away from the truth (the starting point).
DynamicsFitOptions Options() {
  DynamicsFitOptions o;
  o.engine = testing::FerryEngine();
  o.engine.max_fuel_torque_fraction = 0.8;  // truth 1.1
  o.engine.torque_time_constant_s = 0.3;    // truth 0.12
  o.shaft = testing::FerryShaft();
  o.shaft.inertia_kgm2 = 50000.0;           // truth 80000
  o.shaft.friction_static_nm = 1000.0;      // truth 3200
  o.shaft.friction_viscous_nm_per_rps = 1000.0;  // truth 3540
  o.ship = testing::FerryMotion();
  o.ship.added_mass_coefficient = 1.0;      // truth 2.7
  const ShipMotion truth_motion = testing::FerryShipMotion();
  o.propeller = std::make_shared<testing::LinearPropeller>();
  o.resistance = std::shared_ptr<const ResistanceModel>(
      std::make_shared<ConventionalResistance>(
          dynamic_cast<const ConventionalResistance&>(truth_motion.resistance_model())));
  o.propulsion_factors = std::make_shared<FixedPropulsionFactors>(0.133, 0.144);
  return o;
}

// Noise-free, so the only error left is the fit's own model of the run: it sees the inputs as
// 20 ms samples (linearly interpolated) where the simulation used the continuous functions. For
// the fastest input component (period 0.9 s) linear interpolation is off by up to
// (omega dt)^2 / 8 = (2 pi / 0.9 * 0.02)^2 / 8 = 2.4e-3 of its amplitude, a bias that reaches
// the parameters seen through the fast dynamics: the engine lag (0.12 s, six samples) most, then
// the shaft's friction split (correlation -0.995 between static and viscous) and its inertia;
// the gain and the surge mass, set by the slow components, hardly. Measured (relative): gain
// 6.8e-7, lag 9.2e-4, inertia 4.7e-5, static friction 3.2e-4, viscous 1.4e-4, surge mass
// 1.8e-8, added-mass coefficient 2.9e-7, each far above its standard error (lag: 2e-5), i.e.
// bias, not noise. Tolerances: the lag at the interpolation bound 2.5e-3; the others a little
// over three times the measured bias (the run is deterministic), so a fit that lost a factor of
// three in accuracy fails here where the former 1 % let it pass.
TEST(FitDynamics, RecoversTheSimulatorsOwnParametersWithinTheBiasOfItsInputInterpolation) {
  const train::Table log = SimulateManoeuvre(120.0);
  const DynamicsFitResult r = FitDynamics({log}, Options());
  const DieselEngine truth_engine(testing::FerryEngine());
  const ShaftParameters truth_shaft = testing::FerryShaft();
  const ShipMotion truth_motion = testing::FerryShipMotion();
  const double truth_mass = truth_motion.Mass(23500.0) + truth_motion.AddedMass(23500.0);
  for (const FitSummary& s : r.summaries) {
    EXPECT_TRUE(s.success) << FormatFitReport(s);
    std::cout << FormatFitReport(s);
  }
  EXPECT_NEAR(r.diesel_gain_nm / truth_engine.torque_gain_nm(), 1.0, 3e-6);
  EXPECT_NEAR(r.diesel_time_constant_s / 0.12, 1.0, 2.5e-3);
  EXPECT_NEAR(r.shaft_inertia_kgm2 / truth_shaft.inertia_kgm2, 1.0, 2e-4);
  EXPECT_NEAR(r.friction_static_nm / truth_shaft.friction_static_nm, 1.0, 1e-3);
  EXPECT_NEAR(r.friction_viscous_nm_per_rps / truth_shaft.friction_viscous_nm_per_rps, 1.0, 5e-4);
  EXPECT_NEAR(r.surge_mass_kg / truth_mass, 1.0, 1e-7);
  EXPECT_NEAR(r.added_mass_coefficient / 2.7, 1.0, 1e-6);
}

TEST(FitDynamics, NoisyTorqueGivesDieselParametersWithinThreeStandardErrors) {
  DynamicsFitOptions o = Options();
  o.fit_shaft = o.fit_surge = false;
  const train::Table log = SimulateManoeuvre(60.0, 2000.0, 0.0, 5);
  const DynamicsFitResult r = FitDynamics({log}, o);
  const DieselEngine truth_engine(testing::FerryEngine());
  ASSERT_EQ(r.summaries.size(), 1u);
  ASSERT_TRUE(r.summaries[0].covariance_available);
  EXPECT_LT(std::abs(r.diesel_gain_nm - truth_engine.torque_gain_nm()), 3.0 * r.diesel_gain_nm_se);
  EXPECT_LT(std::abs(r.diesel_time_constant_s - 0.12), 3.0 * r.diesel_time_constant_s_se);
  EXPECT_NEAR(r.summaries[0].residuals.rmse, 2000.0 / testing::FerryShaft().gear_ratio, 100.0);
}

// At a 1 s log period the ferry's engine lag (0.12 s) is far below the sample interval: one RK4
// step per interval is unstable there (h > 2.78 tau_c), so the diesel fit must sub-step. The
// torque is the component's own ODE integrated finely under a slow fuel-index sine.
TEST(FitDynamics, DieselFitOnOneSecondSamplesConvergesWithALagFarBelowTheSampleInterval) {
  const DieselEngine engine(testing::FerryEngine());
  auto fuel = [](double t) { return 0.62 + 0.08 * std::sin(kTwoPi * t / 40.0); };
  const int samples = 301;
  Eigen::MatrixXd v(samples, 3);
  using Scalar1 = Eigen::Matrix<double, 1, 1>;
  Scalar1 q;
  q[0] = engine.torque_gain_nm() * fuel(0.0);
  RungeKutta4<Scalar1> stepper;
  double t = 0.0;
  const double gear = testing::FerryShaft().gear_ratio;
  for (int k = 0; k < samples; ++k) {
    v.row(k) << t, fuel(t), gear * q[0];
    for (int s = 0; s < 200; ++s) {
      stepper.DoStep([&](const Scalar1& y, double time, Scalar1* dydt) {
        (*dydt)[0] = engine.TorqueRate(y[0], fuel(time), 0.0);
      }, &q, t, 0.005);
      t += 0.005;
    }
  }
  const train::Table log({"time_s", "meas_fuel_index", "meas_shaft_torque_nm"}, v);
  DynamicsFitOptions o = Options();
  o.fit_shaft = o.fit_surge = false;
  const DynamicsFitResult r = FitDynamics({log}, o);
  ASSERT_EQ(r.summaries.size(), 1u);
  EXPECT_TRUE(r.summaries[0].success) << r.summaries[0].termination;
  EXPECT_TRUE(std::isfinite(r.summaries[0].residuals.rmse));
  EXPECT_NEAR(r.diesel_gain_nm / engine.torque_gain_nm(), 1.0, 1e-3);
  // The lag's only trace at this period is K_y tau_c dY/dt (0.15 % of the torque): loose bound.
  EXPECT_NEAR(r.diesel_time_constant_s / 0.12, 1.0, 0.25);
}

TEST(FitDynamics, MissingChannelIsNamed) {
  const train::Table log = SimulateManoeuvre(2.0);
  Eigen::MatrixXd v(log.num_rows(), 2);
  v << log.Column("time_s"), log.Column("meas_fuel_index");
  const train::Table partial({"time_s", "meas_fuel_index"}, v);
  DynamicsFitOptions o = Options();
  o.fit_shaft = o.fit_surge = false;
  try {
    FitDynamics({partial}, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'meas_shaft_torque_nm'"), std::string::npos) << e.what();
  }
}

TEST(FitDynamics, NonIncreasingTimeIsAnError) {
  train::Table log = SimulateManoeuvre(2.0);
  log.MutableColumn("time_s")[5] = log.Column("time_s")[4];
  DynamicsFitOptions o = Options();
  o.fit_shaft = o.fit_surge = false;
  try {
    FitDynamics({log}, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("must increase strictly"), std::string::npos) << e.what();
  }
}

TEST(FitDynamics, MissingComponentModelIsNamed) {
  DynamicsFitOptions o = Options();
  o.propeller = nullptr;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("propeller"), std::string::npos);
  o = Options();
  o.shaft.gear_ratio = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("gear_ratio"), std::string::npos) << error;
}

}  // namespace
}  // namespace propsense::plant
