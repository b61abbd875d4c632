#include "propsense/plant/hydrodynamics/holtrop_mennen.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "propsense/plant/units.h"
#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

// Published inputs of the Holtrop & Mennen (1982) worked example (domain.md 3.8).
HoltropMennenInput WorkedExample() {
  HoltropMennenInput in;
  in.length_waterline_m = 205.0;
  in.beam_m = 32.0;
  in.draught_fore_m = 10.0;
  in.draught_aft_m = 10.0;
  in.displaced_volume_m3 = 37500.0;
  in.lcb_percent = -0.75;
  in.midship_coefficient = 0.98;
  in.waterplane_coefficient = 0.75;
  in.bulb_area_m2 = 20.0;
  in.bulb_centre_height_m = 4.0;
  in.transom_area_m2 = 16.0;
  in.wetted_surface_m2 = 7381.45;
  in.appendage_area_m2 = 50.0;
  in.appendage_form_factor = 1.5;  // the example's 1+k2 is not published (domain.md 3.8: [U])
  in.stern_shape_coefficient = 10.0;
  in.propeller_diameter_m = 8.0;
  in.propeller_count = 1;
  in.water_density_kgpm3 = 1025.0;
  in.kinematic_viscosity_m2ps = 1.18831e-6;  // sea water at 15 C, as the paper (domain.md 3.8)
  in.half_entrance_angle_deg = 12.08;
  return in;
}

HoltropMennenOptions Options1982() {
  HoltropMennenOptions options;
  options.form_factor = HoltropMennenForm::k1982;
  options.wave_low_speed = HoltropMennenForm::k1982;
  return options;
}

double ExampleSpeed() { return KnotsToMetresPerSecond(25.0); }

// Relative tolerance against the published components: 0.05 %, a little above what the method
// achieves here (the issue's 0.5 % was ten times looser than the result).
constexpr double kPublishedTolerance = 0.0005;

void ExpectWithin(double actual, double published, double relative, const char* what) {
  EXPECT_NEAR(actual, published, relative * std::abs(published)) << what;
}

TEST(HoltropMennen, WorkedExampleReproducesPublishedIntermediates) {
  const HoltropMennenResult r = ComputeHoltropMennen(WorkedExample(), ExampleSpeed(), Options1982());
  // Published values printed to 4-5 digits (HM 1982 example, via the ydeos test file).
  EXPECT_NEAR(r.froude_number, 0.2868, 0.00005);
  EXPECT_NEAR(r.length_of_run_m, 81.385, 0.0005);
  EXPECT_NEAR(r.c12, 0.5102, 0.00005);
  EXPECT_NEAR(r.c13, 1.03, 1e-12);
  EXPECT_NEAR(r.form_factor_1k1, 1.156, 0.0005);
  EXPECT_NEAR(r.frictional_coefficient, 0.00139, 0.000005);
  EXPECT_NEAR(r.c7, 0.1561, 0.00005);
  EXPECT_NEAR(r.c1, 1.398, 0.0005);
  EXPECT_NEAR(r.c3, 0.02119, 0.000005);
  EXPECT_NEAR(r.c2, 0.7595, 0.00005);
  EXPECT_NEAR(r.c5, 0.9592, 0.00005);
  EXPECT_NEAR(r.m1, -2.1274, 0.00005);
  EXPECT_NEAR(r.m2, -0.17087, 0.000005);
  EXPECT_NEAR(r.lambda, 0.6513, 0.00005);
  EXPECT_NEAR(r.c15, -1.69385, 1e-12);
  EXPECT_NEAR(r.bulb_emergence, 0.6261, 0.00005);
  // Published 1.5084; we (and domain.md's recomputation) get 1.50835, just under the rounding
  // half-interval: allow one unit in the last printed digit.
  EXPECT_NEAR(r.bulb_froude_number, 1.5084, 0.0001);
  EXPECT_NEAR(r.transom_froude_number, 5.433, 0.0015);  // published 5.433, we get 5.4324
  EXPECT_EQ(r.c6, 0.0);
  EXPECT_EQ(r.transom_n, 0.0);
  EXPECT_NEAR(r.c4, 0.04, 1e-12);
  EXPECT_NEAR(r.correlation_allowance, 0.000352, 0.0000005);
}

TEST(HoltropMennen, WorkedExampleResistanceComponentsWithinFiveHundredthsOfAPercentOfPublished) {
  const HoltropMennenResult r = ComputeHoltropMennen(WorkedExample(), ExampleSpeed(), Options1982());
  ExpectWithin(r.frictional_n, 869.63e3, kPublishedTolerance, "R_F");
  ExpectWithin(r.wave_n, 557.11e3, kPublishedTolerance, "R_W (m2 form)");
  // R_APP is printed to three digits (8.83 kN, +-5 N) and its 1+k2 is not published: 0.12 %.
  ExpectWithin(r.appendage_n, 8.83e3, 0.0012, "R_APP with 1+k2 = 1.5");
  EXPECT_NEAR(r.bulb_n, 0.05e3, 0.005e3);
}

TEST(HoltropMennen, HalfEntranceAngleRegressionGivesThePublishedInput) {
  HoltropMennenInput in = WorkedExample();
  in.half_entrance_angle_deg.reset();
  EXPECT_NEAR(HoltropMennenHalfEntranceAngle(in), 12.08, 0.005);
  const HoltropMennenResult r = ComputeHoltropMennen(in, ExampleSpeed(), Options1982());
  EXPECT_NEAR(r.half_entrance_angle_deg, 12.0775, 0.00005);
}

TEST(HoltropMennen, WorkedExampleCorrelationAllowanceNeedsTheAppendageAreaToMatchThePaper) {
  // Documented formula R_A = 1/2 rho V^2 S C_A with the bare-hull S gives 220.57 kN, 0.64 % below
  // the published 221.98 kN: outside 0.5 %. Since c4 = 0.04, C_A depends on L only
  // (0.006 (L+100)^-0.16 - 0.00205 = 0.00035250); 221.98 kN would need C_A = 0.00035475 with S,
  // which no rounding of the printed 0.000352 allows, but C_A = 0.00035236 with S + S_APP =
  // 7431.45 m^2, within the printed rounding. So the paper's R_A used the total wetted area.
  HoltropMennenOptions options = Options1982();
  const HoltropMennenResult bare = ComputeHoltropMennen(WorkedExample(), ExampleSpeed(), options);
  EXPECT_NEAR(bare.correlation_n, 220.57e3, 0.005e3);  // recomputed [D], documented formula
  EXPECT_GT(std::abs(bare.correlation_n - 221.98e3), kPublishedTolerance * 221.98e3);
  options.correlation_area_includes_appendages = true;
  const HoltropMennenResult total = ComputeHoltropMennen(WorkedExample(), ExampleSpeed(), options);
  ExpectWithin(total.correlation_n, 221.98e3, kPublishedTolerance, "R_A with S + S_APP");
  EXPECT_NEAR(total.correlation_n, 221.98e3, 0.001 * 221.98e3);  // in fact within 0.1 %
  // Sum of the published components, 1793.26 kN (domain.md 3.8).
  ExpectWithin(total.total_n, 1793.26e3, kPublishedTolerance, "R_T with S + S_APP in R_A");
}

TEST(HoltropMennen, TotalIsTheSumOfTheComponents) {
  const HoltropMennenResult r = ComputeHoltropMennen(WorkedExample(), ExampleSpeed(), Options1982());
  EXPECT_NEAR(r.total_n,
              r.frictional_n * r.form_factor_1k1 + r.appendage_n + r.wave_n + r.bulb_n +
                  r.transom_n + r.correlation_n,
              1e-6);
  // Against the published total, 1793.26 kN (the sum of the published components, domain.md
  // 3.8): the default options (bare-hull S in R_A, as documented) give 1791.98 kN, 0.07 % low;
  // the whole gap is R_A's (WorkedExampleCorrelationAllowanceNeedsTheAppendageArea...).
  EXPECT_NEAR(r.total_n, 1793.26e3, 0.001 * 1793.26e3);
  EXPECT_LT(r.total_n, 1793.26e3);
  EXPECT_NEAR(r.total_n - 1793.26e3, r.correlation_n - 221.98e3, 0.002 * 1793.26e3);
}

TEST(HoltropMennen, WaveResistanceM4FormMatchesTheRecomputedValue) {
  HoltropMennenOptions options = Options1982();
  options.wave_low_speed = HoltropMennenForm::k1984;
  const HoltropMennenResult r = ComputeHoltropMennen(WorkedExample(), ExampleSpeed(), options);
  EXPECT_NEAR(r.wave_n, 553.79e3, 0.05e3);  // domain.md 3.8 [D]
  EXPECT_NEAR(r.m4, 0.4 * -1.69385 * std::exp(-0.034 * std::pow(r.froude_number, -3.29)), 1e-12);
}

TEST(HoltropMennen, WettedSurfaceRegressionReproducesTheExamplesGivenArea) {
  HoltropMennenInput in = WorkedExample();
  EXPECT_NEAR(HoltropMennenWettedSurface(in), 7381.45, 0.01);
  in.wetted_surface_m2.reset();
  const HoltropMennenResult r = ComputeHoltropMennen(in, ExampleSpeed(), Options1982());
  EXPECT_NEAR(r.wetted_surface_m2, 7381.45, 0.01);
  ExpectWithin(r.frictional_n, 869.63e3, kPublishedTolerance, "R_F with regression S");
}

TEST(HoltropMennen, IttcLineHasItsClosedFormAtRoundReynoldsNumbers) {
  EXPECT_NEAR(IttcFrictionCoefficient(1e9), 0.075 / 49.0, 1e-15);
  EXPECT_NEAR(IttcFrictionCoefficient(1e7), 0.075 / 25.0, 1e-15);
}

TEST(HoltropMennen, SingleScrewPropulsionFactorsOfTheExampleMatchTheRecomputedSets) {
  HoltropMennenInput in = WorkedExample();
  in.expanded_area_ratio = 0.7;
  HoltropMennenOptions options = Options1982();
  const HoltropMennenResult r = ComputeHoltropMennen(in, ExampleSpeed(), options);
  // Intermediates recomputed in domain.md 3.8 [D].
  EXPECT_NEAR(r.viscous_coefficient, 0.0019597, 0.00000005);
  EXPECT_NEAR(r.cp1, 0.5477, 0.00005);
  EXPECT_NEAR(r.c9, 14.40, 0.005);
  EXPECT_NEAR(r.c11, 1.25, 1e-12);
  EXPECT_NEAR(r.c19, 0.0420, 0.00005);
  EXPECT_NEAR(r.c20, 1.15, 1e-12);
  EXPECT_NEAR(r.wake_fraction, 0.274, 0.0005);
  EXPECT_NEAR(r.thrust_deduction, 0.198, 0.0005);
  ASSERT_TRUE(r.relative_rotative_efficiency.has_value());
  EXPECT_NEAR(*r.relative_rotative_efficiency,
              0.9922 - 0.05908 * 0.7 + 0.07424 * (r.prismatic_coefficient + 0.0225 * 0.75), 1e-12);
  options.single_screw_factors = SingleScrewFactors::kOlder;
  const HoltropMennenResult older = ComputeHoltropMennen(in, ExampleSpeed(), options);
  EXPECT_NEAR(older.wake_fraction, 0.258, 0.0005);
  EXPECT_NEAR(older.thrust_deduction, 0.175, 0.0005);
}

TEST(HoltropMennen, WaveResistanceIsContinuousAcrossTheSpeedRanges) {
  const HoltropMennenInput in = WorkedExample();
  const double g = 9.81, length = in.length_waterline_m;
  for (double fn : {0.40, 0.55}) {
    const double speed = fn * std::sqrt(g * length);
    const double below = ComputeHoltropMennen(in, speed * (1.0 - 1e-9), Options1982()).wave_n;
    const double above = ComputeHoltropMennen(in, speed * (1.0 + 1e-9), Options1982()).wave_n;
    EXPECT_NEAR(below, above, 1e-5 * std::abs(below)) << "Fn = " << fn;
  }
  // The blend is linear in Fn between the end values.
  const double v40 = 0.40 * std::sqrt(g * length), v55 = 0.55 * std::sqrt(g * length);
  const double w40 = ComputeHoltropMennen(in, v40, Options1982()).wave_n;
  const double w55 = ComputeHoltropMennen(in, v55, Options1982()).wave_n;
  const double wmid = ComputeHoltropMennen(in, 0.5 * (v40 + v55), Options1982()).wave_n;
  EXPECT_NEAR(wmid, 0.5 * (w40 + w55), 1e-6 * w55);
}

TEST(HoltropMennen, RoughnessAboveOneHundredFiftyMicronsRaisesTheCorrelationAllowance) {
  HoltropMennenInput in = WorkedExample();
  const double base = ComputeHoltropMennen(in, ExampleSpeed(), Options1982()).correlation_allowance;
  in.hull_roughness_m = 150e-6;
  EXPECT_DOUBLE_EQ(ComputeHoltropMennen(in, ExampleSpeed(), Options1982()).correlation_allowance, base);
  in.hull_roughness_m = 300e-6;
  const double rough = ComputeHoltropMennen(in, ExampleSpeed(), Options1982()).correlation_allowance;
  EXPECT_NEAR(rough - base, (0.105 * std::cbrt(300e-6) - 0.005579) / std::cbrt(205.0), 1e-15);
  EXPECT_GT(rough, base);
  in.correlation_allowance = 0.0004;
  in.hull_roughness_m.reset();
  EXPECT_DOUBLE_EQ(ComputeHoltropMennen(in, ExampleSpeed(), Options1982()).correlation_allowance,
                   0.0004);
}

TEST(HoltropMennen, BowThrusterOpeningAddsRhoVSquaredPiDSquaredCbto) {
  HoltropMennenInput in = WorkedExample();
  const double base = ComputeHoltropMennen(in, ExampleSpeed(), Options1982()).appendage_n;
  in.bow_thruster_diameter_m = 2.5;
  in.bow_thruster_opening_coefficient = 0.003;
  const HoltropMennenResult r = ComputeHoltropMennen(in, ExampleSpeed(), Options1982());
  const double v = ExampleSpeed();
  EXPECT_NEAR(r.bow_thruster_n, 1025.0 * v * v * kPi * 2.5 * 2.5 * 0.003, 1e-9);
  EXPECT_NEAR(r.appendage_n, base + r.bow_thruster_n, 1e-9);
  in.bow_thruster_opening_coefficient.reset();
  std::string error;
  EXPECT_FALSE(in.IsValid(&error));
  EXPECT_NE(error.find("bow_thruster"), std::string::npos);
}

TEST(HoltropMennen, InvalidInputNamesTheField) {
  HoltropMennenInput in = WorkedExample();
  in.kinematic_viscosity_m2ps = 0.0;
  std::string error;
  EXPECT_FALSE(in.IsValid(&error));
  EXPECT_NE(error.find("kinematic_viscosity_m2ps"), std::string::npos) << error;
  EXPECT_THROW(ComputeHoltropMennen(in, ExampleSpeed(), Options1982()), InputError);
  in = WorkedExample();
  in.appendage_form_factor = 0.0;
  EXPECT_FALSE(in.IsValid(&error));
  EXPECT_NE(error.find("appendage_form_factor"), std::string::npos) << error;
  EXPECT_THROW(ComputeHoltropMennen(WorkedExample(), 0.0, Options1982()), InputError);
}

TEST(HoltropMennen, EnumsRoundTripThroughStrings) {
  for (HoltropMennenForm f : {HoltropMennenForm::k1982, HoltropMennenForm::k1984}) {
    HoltropMennenForm back{};
    ASSERT_TRUE(FromString(ToString(f), &back));
    EXPECT_EQ(back, f);
  }
  for (SingleScrewFactors f : {SingleScrewFactors::k1984, SingleScrewFactors::kOlder}) {
    SingleScrewFactors back{};
    ASSERT_TRUE(FromString(ToString(f), &back));
    EXPECT_EQ(back, f);
  }
  HoltropShipType type{};
  ASSERT_TRUE(FromString("roro_ferry", &type));
  EXPECT_EQ(type, HoltropShipType::kRoRoFerry);
  HoltropMennenForm form{};
  EXPECT_FALSE(FromString("1983", &form));
}

// ---- The illustrative ferry of domain.md 5.3 --------------------------------------------------

// The inputs of domain.md 5.3's table (even keel, C_WP 0.82, the same bulb, transom and lcb at
// both draughts): a regression of the method against that independent computation.
HoltropMennenInput DomainTableInput(double displacement_t, double draught_m) {
  HoltropMennenInput in;  // domain.md 5.3 [D]
  in.length_waterline_m = 180.0;
  in.beam_m = 28.0;
  in.draught_fore_m = draught_m;
  in.draught_aft_m = draught_m;
  in.displaced_volume_m3 = displacement_t * 1000.0 / 1025.0;
  in.lcb_percent = -1.0;
  in.midship_coefficient = 0.97;
  in.waterplane_coefficient = 0.82;
  in.bulb_area_m2 = 12.0;
  in.bulb_centre_height_m = 2.8;
  in.transom_area_m2 = 10.0;
  in.appendage_area_m2 = 120.0;
  in.appendage_form_factor = 2.0;
  in.stern_shape_coefficient = 0.0;
  in.propeller_diameter_m = 5.0;
  in.propeller_count = 2;
  in.water_density_kgpm3 = 1025.0;
  in.kinematic_viscosity_m2ps = 1.18831e-6;
  return in;
}

// The ferry's loading-condition table (datasets/ships/ferry.json, [D]).
HullParticulars Ferry() {
  HullParticulars hull;
  hull.length_waterline_m = 180.0;
  hull.beam_m = 28.0;
  hull.appendage_area_m2 = 120.0;
  hull.appendage_form_factor = 2.0;
  hull.stern_shape_coefficient = 0.0;
  hull.water_density_kgpm3 = 1025.0;
  hull.kinematic_viscosity_m2ps = 1.18831e-6;
  hull.propeller_diameter_m = 5.0;
  hull.propeller_count = 2;
  // displacement, T_F, T_A, L_WL, C_B, C_M, C_WP, lcb, A_T, A_BT, h_B, S (0: regression)
  hull.conditions = {{16500.0, 4.600, 5.800, 176.00, 0.6282, 0.9596, 0.7450, -2.70, 0.20, 9.42, 2.01, 0.0},
                     {18250.0, 5.214, 6.107, 177.02, 0.6346, 0.9629, 0.7529, -2.17, 1.29, 9.99, 2.17, 0.0},
                     {20000.0, 5.820, 6.410, 178.03, 0.6401, 0.9657, 0.7608, -1.73, 3.28, 10.67, 2.39, 0.0},
                     {21750.0, 6.416, 6.708, 179.03, 0.6451, 0.9680, 0.7685, -1.34, 6.14, 11.47, 2.65, 0.0},
                     {23500.0, 7.000, 7.000, 180.00, 0.6498, 0.9700, 0.7760, -1.00, 9.81, 12.38, 2.95, 0.0}};
  return hull;
}

TEST(HoltropMennen, FerryTableOfDomainReferenceIsReproducedToThePrintedDigits) {
  const HoltropMennenOptions options;  // defaults: 1982 form factor, m4 wave form
  const double speeds[] = {2, 4, 6, 7, 8, 9, 10};
  const double full_kn[] = {32.5, 118.2, 251.0, 339.6, 452.1, 598.7, 791.8};
  const double ballast_kn[] = {31.3, 115.1, 241.0, 321.8, 419.6, 540.3, 689.3};
  const double fn[] = {0.048, 0.095, 0.143, 0.167, 0.190, 0.214, 0.238};
  const double full_mw[] = {0.07, 0.47, 1.51, 2.38, 3.62, 5.39, 7.92};
  const double ballast_mw[] = {0.06, 0.46, 1.45, 2.25, 3.36, 4.86, 6.89};
  const HoltropMennenInput full = DomainTableInput(23500.0, 7.0);
  const HoltropMennenInput ballast = DomainTableInput(16500.0, 5.2);
  for (int i = 0; i < 7; ++i) {
    const HoltropMennenResult rf = ComputeHoltropMennen(full, speeds[i], options);
    const HoltropMennenResult rb = ComputeHoltropMennen(ballast, speeds[i], options);
    EXPECT_NEAR(rf.total_n / 1e3, full_kn[i], 0.05) << speeds[i] << " m/s full";
    EXPECT_NEAR(rb.total_n / 1e3, ballast_kn[i], 0.05) << speeds[i] << " m/s ballast";
    EXPECT_NEAR(rf.froude_number, fn[i], 0.0005);
    EXPECT_NEAR(rf.total_n * speeds[i] / 1e6, full_mw[i], 0.005) << speeds[i];  // P_E = R_T U
    EXPECT_NEAR(rb.total_n * speeds[i] / 1e6, ballast_mw[i], 0.005) << speeds[i];
  }
  const HoltropMennenResult rf = ComputeHoltropMennen(full, 8.0, options);
  const HoltropMennenResult rb = ComputeHoltropMennen(ballast, 8.0, options);
  EXPECT_NEAR(rf.form_factor_1k1, 1.157, 0.0005);
  EXPECT_NEAR(rb.form_factor_1k1, 1.133, 0.0005);
  EXPECT_NEAR(rf.wake_fraction, 0.133, 0.0005);
  EXPECT_NEAR(rf.thrust_deduction, 0.144, 0.0005);
  EXPECT_NEAR(rb.wake_fraction, 0.108, 0.0005);
  EXPECT_NEAR(rb.thrust_deduction, 0.122, 0.0005);
  // Twin-screw t = 0.325 C_B - 0.1885 D / sqrt(B T) does not depend on speed.
  EXPECT_DOUBLE_EQ(ComputeHoltropMennen(full, 3.0, options).thrust_deduction, rf.thrust_deduction);
}

TEST(HoltropMennen, FerryResistanceRisesWithDisplacementAtEverySpeedFromThreeMetresPerSecond) {
  // The seed's Fig. 7 orders the R(u) curves from 16 500 t (lowest) to 23 500 t (highest).
  const HullParticulars hull = Ferry();
  const HoltropMennenOptions options;
  for (double u = 3.0; u <= 12.0 + 1e-9; u += 0.25) {
    double previous = 0.0;
    for (double m = 16500.0; m <= 23500.0 + 1e-9; m += 250.0) {
      const double r =
          ComputeHoltropMennen(MakeHoltropMennenInput(hull, hull.AtDisplacement(m)), u, options).total_n;
      EXPECT_GT(r, previous) << u << " m/s, " << m << " t";
      previous = r;
    }
  }
}

TEST(HoltropMennen, FerryTrimAndBulbImmersionEnterThroughTheForeAndAftDraughts) {
  const HullParticulars hull = Ferry();
  const HoltropMennenInput ballast = MakeHoltropMennenInput(hull, hull.conditions[0]);
  EXPECT_EQ(ballast.draught_fore_m, 4.6);
  EXPECT_EQ(ballast.draught_aft_m, 5.8);
  EXPECT_EQ(ballast.length_waterline_m, 176.0);
  // P_B = 0.56 sqrt(A_BT) / (T_F - 1.5 h_B) uses T_F (HM 1982): at even keel 5.2 m the bulb
  // would be deeper and its emergence smaller.
  const HoltropMennenResult trimmed = ComputeHoltropMennen(ballast, 6.0, HoltropMennenOptions{});
  EXPECT_NEAR(trimmed.bulb_emergence, 0.56 * std::sqrt(9.42) / (4.6 - 1.5 * 2.01), 1e-12);
  HoltropMennenInput even = ballast;
  even.draught_fore_m = even.draught_aft_m = 5.2;
  EXPECT_LT(ComputeHoltropMennen(even, 6.0, HoltropMennenOptions{}).bulb_n, trimmed.bulb_n);
}

TEST(HoltropMennen, GivenWettedSurfaceOfAConditionReplacesTheRegression) {
  HullParticulars hull = Ferry();
  EXPECT_FALSE(MakeHoltropMennenInput(hull, hull.conditions[2]).wetted_surface_m2.has_value());
  hull.conditions[2].wetted_surface_m2 = 5000.0;
  const HoltropMennenInput in = MakeHoltropMennenInput(hull, hull.conditions[2]);
  ASSERT_TRUE(in.wetted_surface_m2.has_value());
  EXPECT_EQ(*in.wetted_surface_m2, 5000.0);
  EXPECT_EQ(ComputeHoltropMennen(in, 6.0, HoltropMennenOptions{}).wetted_surface_m2, 5000.0);
}

TEST(HoltropMennen, FerryBallastIsReportedOutsideTheRoRoRangeByName) {
  // B/T = 28 / T: 5.38 in ballast, 4.0 at full load; the ro-ro range ends at 4.0.
  const std::vector<ValidityIssue> issues =
      CheckHoltropMennenValidity(Ferry(), 10.0, HoltropShipType::kRoRoFerry);
  ASSERT_EQ(issues.size(), 4u);
  EXPECT_EQ(issues[0].parameter, "conditions[0].B/T");
  EXPECT_NEAR(issues[0].value, 28.0 / 5.2, 1e-12);
  EXPECT_EQ(issues[0].max, 4.0);
  EXPECT_NE(issues[0].ToString().find("B/T = 5.38"), std::string::npos) << issues[0].ToString();
  EXPECT_EQ(issues[3].parameter, "conditions[3].B/T");
  // A speed beyond Fn 0.35 adds a Froude-number issue for every condition.
  const double too_fast = 0.36 * std::sqrt(9.81 * 180.0);
  EXPECT_EQ(CheckHoltropMennenValidity(Ferry(), too_fast, HoltropShipType::kRoRoFerry).size(), 9u);
  EXPECT_TRUE(CheckHoltropMennenValidity(MakeHoltropMennenInput(Ferry(), Ferry().conditions[4]),
                                         10.0, HoltropShipType::kRoRoFerry)
                  .empty());
}

HoltropMennenTableOptions FerryTableOptions() {
  HoltropMennenTableOptions options;
  options.max_speed_mps = 12.0;
  return options;
}

TEST(HoltropMennen, TabulatedResistanceIsWithinFiveHundredthsOfAPercentOfDirectEvaluation) {
  const HullParticulars hull = Ferry();
  const HoltropMennenTableOptions options = FerryTableOptions();
  const HoltropMennenResistance table(hull, options);
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> speed(1.0, 12.0), mass(16500.0, 23500.0);
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double u = speed(rng), m = mass(rng);
    const double direct =
        ComputeHoltropMennen(MakeHoltropMennenInput(hull, hull.AtDisplacement(m)), u, options.method)
            .total_n;
    worst = std::max(worst, std::abs(table.Resistance(u, m) - direct) / direct);
  }
  EXPECT_LT(worst, 5e-4);
  // At the nodes the table is exact.
  const double direct8 =
      ComputeHoltropMennen(MakeHoltropMennenInput(hull, hull.conditions[4]), 8.0, options.method)
          .total_n;
  EXPECT_NEAR(table.Resistance(8.0, 23500.0), direct8, 1e-9 * direct8);
}

TEST(HoltropMennen, TabulatedResistanceHasTheSignOfTheSpeedAndRefusesOutOfRangeArguments) {
  const HoltropMennenResistance table(Ferry(), FerryTableOptions());
  EXPECT_EQ(table.Resistance(0.0, 20000.0), 0.0);
  EXPECT_DOUBLE_EQ(table.Resistance(-5.0, 20000.0), -table.Resistance(5.0, 20000.0));
  EXPECT_GT(table.Resistance(0.3, 20000.0), 0.0);
  EXPECT_THROW(table.Resistance(12.5, 20000.0), InputError);
  EXPECT_THROW(table.Resistance(5.0, 16000.0), InputError);
  EXPECT_THROW(table.Resistance(5.0, 24000.0), InputError);
  HoltropMennenTableOptions bad = FerryTableOptions();
  bad.max_speed_mps = 0.0;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("max_speed_mps"), std::string::npos);
  EXPECT_THROW(HoltropMennenResistance(Ferry(), bad), InputError);
}

TEST(HoltropMennen, TabulatedResistanceIsMonotoneInSpeedAndIncreasesWithDisplacement) {
  const HoltropMennenResistance table(Ferry(), FerryTableOptions());
  double previous = 0.0;
  for (double u = 0.05; u <= 12.0; u += 0.05) {
    const double r = table.Resistance(u, 20000.0);
    EXPECT_GT(r, previous) << u;
    previous = r;
    EXPECT_GT(table.Resistance(u, 23500.0), table.Resistance(u, 16500.0)) << u;
  }
}

TEST(HoltropMennen, TabulatedPropulsionFactorsFollowDirectEvaluation) {
  const HullParticulars hull = Ferry();
  const HoltropMennenTableOptions options = FerryTableOptions();
  const HoltropMennenPropulsionFactors factors(hull, options);
  for (double m : {16500.0, 19000.0, 23500.0}) {
    for (double u : {1.3, 4.7, 8.0, 11.2}) {
      const HoltropMennenResult direct =
          ComputeHoltropMennen(MakeHoltropMennenInput(hull, hull.AtDisplacement(m)), u, options.method);
      EXPECT_NEAR(factors.WakeFraction(u, m), direct.wake_fraction, 5e-4) << u << " " << m;
      EXPECT_NEAR(factors.ThrustDeduction(u, m), direct.thrust_deduction, 5e-4) << u << " " << m;
    }
  }
  EXPECT_DOUBLE_EQ(factors.WakeFraction(-4.0, 20000.0), factors.WakeFraction(4.0, 20000.0));
  EXPECT_THROW(factors.WakeFraction(13.0, 20000.0), InputError);
}

}  // namespace
// The shared tabulation (one HM evaluation per node for R, w and t) must give exactly the values
// of ComputeHoltropMennen at each node, so that a ship built from it simulates bit for bit as
// one built from separate tables.
TEST(HoltropMennen, SharedTabulationHoldsExactlyTheDirectValuesAtEveryNode) {
  const HullParticulars hull = Ferry();
  const HoltropMennenTableOptions options = FerryTableOptions();
  const HoltropMennenTabulation t = TabulateHoltropMennen(hull, options);
  ASSERT_GE(t.speed_nodes, 2);
  ASSERT_EQ(t.displacement_nodes, options.displacement_nodes);
  EXPECT_EQ(t.min_displacement_t, hull.min_displacement_t());
  EXPECT_EQ(t.max_displacement_t, hull.max_displacement_t());
  const std::size_t size = static_cast<std::size_t>(t.speed_nodes) * t.displacement_nodes;
  ASSERT_EQ(t.resistance_per_speed2.size(), size);
  ASSERT_EQ(t.wake_fraction.size(), size);
  ASSERT_EQ(t.thrust_deduction.size(), size);
  for (int d : {0, 7, t.displacement_nodes - 1}) {
    const double m = t.min_displacement_t +
                     (t.max_displacement_t - t.min_displacement_t) * d / (t.displacement_nodes - 1);
    const HoltropMennenInput input = MakeHoltropMennenInput(hull, hull.AtDisplacement(m));
    for (int i : {1, 2, 37, t.speed_nodes - 1}) {
      const double u = t.speed_step_mps * i;
      const HoltropMennenResult direct = ComputeHoltropMennen(input, u, options.method);
      const std::size_t k = static_cast<std::size_t>(d) * t.speed_nodes + i;
      EXPECT_EQ(t.resistance_per_speed2[k], direct.total_n / (u * u)) << d << " " << i;
      EXPECT_EQ(t.wake_fraction[k], direct.wake_fraction) << d << " " << i;
      EXPECT_EQ(t.thrust_deduction[k], direct.thrust_deduction) << d << " " << i;
    }
    const std::size_t column = static_cast<std::size_t>(d) * t.speed_nodes;  // speed 0 = node 1
    EXPECT_EQ(t.resistance_per_speed2[column], t.resistance_per_speed2[column + 1]);
    EXPECT_EQ(t.wake_fraction[column], t.wake_fraction[column + 1]);
    EXPECT_EQ(t.thrust_deduction[column], t.thrust_deduction[column + 1]);
  }
  const HoltropMennenResistance shared_r(t), own_r(hull, options);
  const HoltropMennenPropulsionFactors shared_f(t), own_f(hull, options);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> speed(-12.0, 12.0), mass(16500.0, 23500.0);
  for (int k = 0; k < 200; ++k) {
    const double u = speed(rng), m = mass(rng);
    EXPECT_EQ(shared_r.Resistance(u, m), own_r.Resistance(u, m)) << u << " " << m;
    EXPECT_EQ(shared_f.WakeFraction(u, m), own_f.WakeFraction(u, m)) << u << " " << m;
    EXPECT_EQ(shared_f.ThrustDeduction(u, m), own_f.ThrustDeduction(u, m)) << u << " " << m;
  }
  HoltropMennenTableOptions bad = options;
  bad.displacement_nodes = 1;
  EXPECT_THROW(TabulateHoltropMennen(hull, bad), InputError);
}

}  // namespace propsense::plant
