// The conventional-model file: SHA-256, JSON round trip, strict loading, conversions to the
// benchmark components, and the identification run on files.
#include "propsense/plant/conventional_model.h"

#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "propsense/plant/hull.h"
#include "propsense/plant/integrator.h"
#include "propsense/plant/propulsion_plant.h"
#include "propsense/train/atomic_file.h"
#include "propsense/train/csv.h"
#include "propsense/train/error.h"
#include "test_fixtures.h"

namespace propsense::plant {
namespace {

TEST(Sha256, MatchesTheFips180Examples) {
  // FIPS 180-4 / NIST CSRC example values.
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("propsense_conventional_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Synthetic open water (exact bilinear-in-J cubic surface) and towing tank.
void WriteData(const std::filesystem::path& dir) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  {
    Eigen::MatrixXd v(60, 4);
    int r = 0;
    for (double p : {0.6, 0.8, 1.0, 1.2, 1.4}) {
      for (int k = 0; k < 12; ++k) {
        const double j = 0.7 * p * k / 11.0;
        v.row(r++) << p, j, 0.02 + 0.42 * p - (0.28 - 0.04 * p) * j - 0.08 * j * j + 1e-3 * noise(rng),
            0.004 + 0.045 * p * p - (0.01 + 0.02 * p) * j + 1e-4 * noise(rng);
      }
    }
    train::WriteCsv((dir / "open_water.csv").string(),
                    train::Table({"pitch_ratio", "advance_ratio", "kt", "kq"}, v));
  }
  {
    Eigen::MatrixXd v(30, 3);
    for (int k = 0; k < 30; ++k) {
      const double u = 1.0 + 9.0 * (k % 15) / 14.0;
      const double d = k < 15 ? 16500.0 : 23500.0;
      const double c1 = k < 15 ? 6200.0 : 6500.0;
      v.row(k) << d, u, 2000.0 * u + c1 * u * u + 40.0 * u * u * u + 2000.0 * noise(rng);
    }
    train::WriteCsv((dir / "towing_tank.csv").string(),
                    train::Table({"displacement_t", "ship_speed_mps", "hull_resistance_n"}, v));
  }
}

ConventionalFitOptions Options(const std::filesystem::path& dir) {
  ConventionalFitOptions o;
  o.open_water_csv = (dir / "open_water.csv").string();
  o.towing_tank_csv = (dir / "towing_tank.csv").string();
  o.open_water.diameter_m = 5.0;
  o.open_water.water_density_kgpm3 = 1025.0;
  o.resistance.fixed_degree = 2;
  return o;
}

TEST(RunConventionalFit, RecordsCoefficientsSourcesWithHashesAndFitStatistics) {
  const auto dir = TempDir("run");
  WriteData(dir);
  const ConventionalModel m = RunConventionalFit(Options(dir));
  ASSERT_TRUE(m.propeller.has_value());
  ASSERT_TRUE(m.hull.has_value());
  EXPECT_FALSE(m.dynamics.has_value());
  ASSERT_EQ(m.sources.size(), 2u);
  EXPECT_EQ(m.sources[0].role, "open_water");
  EXPECT_EQ(m.sources[0].sha256, Sha256Hex(ReadFileToString(m.sources[0].path)));
  EXPECT_EQ(m.sources[0].rows, 60);
  EXPECT_EQ(m.sources[1].role, "towing_tank");
  EXPECT_FALSE(m.propsense_version.empty());
  EXPECT_DOUBLE_EQ(m.hull->nominal.displacement_t, 23500.0);
  EXPECT_NEAR(m.hull->nominal.coefficients[1], 6500.0, 400.0);
  EXPECT_EQ(m.hull->by_displacement.size(), 2u);
  EXPECT_DOUBLE_EQ(NominalMassKg(m), 23500.0e3);
  bool has_surface = false;
  for (const FitSummary& s : m.fits) {
    has_surface |= s.name == "open_water.kt_surface";
    EXPECT_TRUE(s.success) << s.name;
    EXPECT_GT(s.residuals.count, 0) << s.name;
  }
  EXPECT_TRUE(has_surface);
}

TEST(ConventionalModelFile, RoundTripsThroughJsonExactly) {
  const auto dir = TempDir("roundtrip");
  WriteData(dir);
  const ConventionalModel m = RunConventionalFit(Options(dir));
  const std::string path = (dir / "conventional.json").string();
  SaveConventionalModel(path, m);
  const ConventionalModel back = LoadConventionalModel(path);
  EXPECT_EQ(ConventionalModelToJson(back), ConventionalModelToJson(m));
  EXPECT_EQ(back.propeller->thrust_nn, m.propeller->thrust_nn);
  EXPECT_EQ(back.hull->nominal.coefficients, m.hull->nominal.coefficients);
  ASSERT_EQ(back.fits.size(), m.fits.size());
  EXPECT_EQ(back.fits.back().parameters, m.fits.back().parameters);
}

TEST(ConventionalModelFile, RefittingOneSectionKeepsTheOthers) {
  const auto dir = TempDir("partial");
  WriteData(dir);
  ConventionalFitOptions o = Options(dir);
  const ConventionalModel all = RunConventionalFit(o);
  o.target = FitTarget::kResistance;
  o.resistance.fixed_degree = 1;
  const ConventionalModel refit = RunConventionalFit(o, all);
  EXPECT_EQ(refit.propeller->thrust_nn, all.propeller->thrust_nn);
  EXPECT_EQ(refit.hull->nominal.coefficients.size(), 2u);
  EXPECT_EQ(refit.sources.size(), 2u);  // the towing-tank source replaced, not duplicated
}

std::string MinimalJson(const std::string& extra_hull_field = "") {
  return R"({"format": "propsense.conventional_model", "format_version": 1,
  "propsense_version": "0.1.0", "sources": [], "fits": [],
  "hull": {"law": "x", "by_displacement": [],
           "nominal": {"displacement_t": 23500, "max_speed_mps": 10,
                       "coefficients": [2000, 6500, 40], "standard_errors": [1, 2, null])" +
         extra_hull_field + "}}}";
}

TEST(ConventionalModelFile, StrictLoadNamesUnknownMissingAndIllTypedFields) {
  EXPECT_NO_THROW(ConventionalModelFromJson(MinimalJson(), "m.json"));
  auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      ConventionalModelFromJson(text, "m.json");
      FAIL() << "expected InputError containing " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(MinimalJson(R"(, "colour": 1)"), "field 'hull.nominal.colour': unknown field");
  std::string text = MinimalJson();
  text.replace(text.find("\"max_speed_mps\": 10,"), 20, "");
  expect_error(text, "field 'hull.nominal.max_speed_mps': missing");
  text = MinimalJson();
  text.replace(text.find("23500"), 5, "\"heavy\"");
  expect_error(text, "field 'hull.nominal.displacement_t': expected a number");
  text = MinimalJson();
  text.replace(text.find("6500"), 4, "null");
  expect_error(text, "hull.nominal.coefficients[1]");
  expect_error("{\"format\": \"other\"}", "m.json: field");
  expect_error("not json", "m.json: not valid JSON");
}

TEST(ConventionalModel, ConvertsToTheBenchmarkComponents) {
  const ConventionalModel m = ConventionalModelFromJson(MinimalJson(), "m.json");
  const ConventionalResistanceLaw law = ToConventionalResistanceLaw(m);
  EXPECT_EQ(law.coefficients, (std::vector<double>{2000, 6500, 40}));
  EXPECT_DOUBLE_EQ(law.fitted_displacement_t, 23500.0);
  EXPECT_DOUBLE_EQ(law.max_speed_mps, 10.0);
  const ConventionalResistance resistance(law);
  EXPECT_DOUBLE_EQ(resistance.Resistance(8.0, 23500.0), 2000 * 8.0 + 6500 * 64.0 + 40 * 512.0);
  try {
    ToBilinearCoefficients(m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'propeller'"), std::string::npos);
  }
  const auto dir = TempDir("convert");
  WriteData(dir);
  const ConventionalModel fitted = RunConventionalFit(Options(dir));
  const BilinearCoefficients b = ToBilinearCoefficients(fitted);
  EXPECT_DOUBLE_EQ(b.diameter_m, 5.0);
  EXPECT_EQ(b.thrust_nn, fitted.propeller->thrust_nn);
  EXPECT_EQ(b.torque_nva, fitted.propeller->torque_nva);
  EXPECT_DOUBLE_EQ(b.min_pitch_ratio, 0.6);
  EXPECT_DOUBLE_EQ(b.max_pitch_ratio, 1.4);
}

// A 60 s manoeuvre of a plant built from the FITTED conventional propeller and resistance law
// with the test ferry's engine, shaft and hull mass, in the simulate-log layout.
void WriteManoeuvre(const ConventionalModel& m, const std::string& path) {
  const auto factors = std::make_shared<FixedPropulsionFactors>(0.133, 0.144);
  const PropulsionPlant plant(
      PitchActuator(testing::FerryActuator()), DieselEngine(testing::FerryEngine()),
      Shaft(testing::FerryShaft()),
      ShipMotion(testing::FerryMotion(),
                 std::make_shared<ConventionalResistance>(ToConventionalResistanceLaw(m)), factors),
      std::make_shared<BilinearPropeller>(ToBilinearCoefficients(m)));
  auto fuel = [](double t) { return 0.62 + 0.08 * std::sin(0.157 * t) + 0.03 * std::sin(6.9 * t); };
  auto pitch_ref = [](double t) { return 1.0 + 0.15 * std::sin(0.105 * t) + 0.03 * std::sin(0.9 * t); };
  PlantState x;
  x << 1.0, 1.8, plant.engine().torque_gain_nm() * fuel(0.0), 7.5;
  RungeKutta4<PlantState> stepper;
  Eigen::MatrixXd v(3001, 7);
  double t = 0.0;
  for (int k = 0; k <= 3000; ++k) {
    v.row(k) << t, fuel(t), plant.shaft().ShaftTorque(x[kEngineTorqueState]), x[kShaftSpeedState],
        x[kPitchRatioState], x[kShipSpeedState], 23500.0;
    for (int s = 0; s < 4; ++s) {
      stepper.DoStep(
          [&](const PlantState& y, double time, PlantState* dydt) {
            PlantInput input;
            input.fuel_index = fuel(time);
            input.pitch_control_per_s = pitch_ref(time) - y[kPitchRatioState];
            input.displacement_t = 23500.0;
            plant.Derivative(y, input, PlantFaultValues{}, time, dydt);
          },
          &x, t, 0.005);
      t += 0.005;
    }
  }
  train::WriteCsv(path, train::Table({"time_s", "meas_fuel_index", "meas_shaft_torque_nm",
                                      "meas_shaft_speed_rps", "meas_pitch_ratio",
                                      "meas_ship_speed_mps", "displacement_t"},
                                     v));
}

TEST(RunConventionalFit, DynamicsSectionIdentifiesTheEngineShaftAndSurgeMassOnTheFittedModel) {
  const auto dir = TempDir("dynamics");
  WriteData(dir);
  const ConventionalModel statics = RunConventionalFit(Options(dir));
  const std::string manoeuvre = (dir / "manoeuvre.csv").string();
  WriteManoeuvre(statics, manoeuvre);
  ConventionalFitOptions o = Options(dir);
  o.target = FitTarget::kDynamics;
  o.manoeuvre_csvs = {manoeuvre};
  o.dynamics.engine = testing::FerryEngine();
  o.dynamics.engine.max_fuel_torque_fraction = 0.9;
  o.dynamics.shaft = testing::FerryShaft();
  o.dynamics.shaft.inertia_kgm2 = 60000.0;
  o.dynamics.ship = testing::FerryMotion();
  o.dynamics.ship.added_mass_coefficient = 1.5;
  o.dynamics.propulsion_factors = std::make_shared<FixedPropulsionFactors>(0.133, 0.144);
  const ConventionalModel m = RunConventionalFit(o, statics);
  ASSERT_TRUE(m.dynamics.has_value());
  const ShipMotion truth = testing::FerryShipMotion();
  EXPECT_NEAR(m.dynamics->diesel_gain_nm / DieselEngine(testing::FerryEngine()).torque_gain_nm(), 1.0, 0.01);
  EXPECT_NEAR(m.dynamics->diesel_time_constant_s / 0.12, 1.0, 0.01);
  EXPECT_NEAR(m.dynamics->shaft_inertia_kgm2 / 80000.0, 1.0, 0.01);
  EXPECT_NEAR(m.dynamics->surge_mass_kg / (truth.Mass(23500.0) + truth.AddedMass(23500.0)), 1.0, 0.01);
  EXPECT_EQ(m.sources.back().role, "manoeuvre");
  EXPECT_TRUE(m.propeller.has_value());  // kept from the previous model
  // Round trip with the dynamics section.
  const ConventionalModel back = ConventionalModelFromJson(ConventionalModelToJson(m), "m.json");
  EXPECT_EQ(back.dynamics->shaft_inertia_kgm2, m.dynamics->shaft_inertia_kgm2);
}

TEST(RunConventionalFit, MissingInputFileForTheTargetIsNamed) {
  ConventionalFitOptions o;
  o.target = FitTarget::kOpenWater;
  try {
    RunConventionalFit(o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("open_water_csv"), std::string::npos) << e.what();
  }
  EXPECT_EQ(FitTargetFromString("propulsion-factors"), FitTarget::kPropulsionFactors);
  EXPECT_THROW(FitTargetFromString("everything"), InputError);
}

}  // namespace
}  // namespace propsense::plant
