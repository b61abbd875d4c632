#include "propsense/plant/datasets/datasets.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "propsense/plant/machinery/diesel_engine.h"
#include "propsense/plant/hydrodynamics/holtrop_mennen.h"
#include "propsense/plant/hydrodynamics/open_water.h"
#include "propsense/plant/units.h"
#include "propsense/train/csv.h"
#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

namespace fs = std::filesystem;

const std::string kShippedDir = std::string(PROPSENSE_SOURCE_DIR) + "/datasets";
const std::string kShipFile = kShippedDir + "/ships/ferry.json";

// Generation with the default options, once per test suite (ctest runs each test in its own
// process, so the steady-only suite keeps the physics tests at about 0.1 s each; the full
// generation with the manoeuvres takes about 1.2 s and is used by four tests).
template <bool kWithManoeuvres>
class GeneratedDatasetsT : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("propsense_datasets_test_" + std::to_string(::getpid()) +
                         (kWithManoeuvres ? "_all" : "_steady")));
    config_ = new ShipConfig(LoadShipConfig(kShipFile));
    DatasetOptions options;
    options.out_dir = dir_->string();
    options.ship_label = "ferry.json";
    if (!kWithManoeuvres) {
      options.files = {DatasetFile::kTowingTank, DatasetFile::kOpenWater,
                       DatasetFile::kSeaTrials, DatasetFile::kEngineMap};
    }
    report_ = new DatasetReport(GenerateDatasets(*config_, options));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete report_;
    delete config_;
    delete dir_;
  }
  static const train::Table& Generated(const std::string& name) {
    for (const GeneratedFile& f : report_->files) {
      if (f.name == name) return f.table;
    }
    throw InputError("not generated: " + name);
  }
  static Eigen::VectorXd Col(const train::Table& t, const std::string& name) {
    return t.Column(name);
  }
  static inline fs::path* dir_ = nullptr;
  static inline ShipConfig* config_ = nullptr;
  static inline DatasetReport* report_ = nullptr;
};
using GeneratedDatasets = GeneratedDatasetsT<true>;
using SteadyDatasets = GeneratedDatasetsT<false>;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Byte equality, and on a difference the first line that differs (to tell a last-digit change
// from a changed generator at a glance).
void ExpectSameBytes(const std::string& shipped_path, const std::string& regenerated_path,
                     const std::string& name) {
  const std::string a = ReadBytes(shipped_path), b = ReadBytes(regenerated_path);
  if (a == b) return;
  std::istringstream la(a), lb(b);
  std::string x, y;
  int line = 0;
  while (true) {
    ++line;
    const bool more_a = static_cast<bool>(std::getline(la, x));
    const bool more_b = static_cast<bool>(std::getline(lb, y));
    if (!more_a || !more_b || x != y) break;
  }
  ADD_FAILURE() << name << ": not byte-identical to the regeneration, first at line " << line
                << "\n  shipped:     " << x << "\n  regenerated: " << y;
}

// Standard deviation of (measured - true) / sigma over a column pair.
double NormalisedErrorStd(const Eigen::VectorXd& measured, const Eigen::VectorXd& truth,
                          const MeasurementNoise& noise) {
  double sum = 0.0, sum2 = 0.0;
  for (Eigen::Index i = 0; i < measured.size(); ++i) {
    const double z = (measured[i] - truth[i]) / noise.Sigma(truth[i]);
    sum += z;
    sum2 += z * z;
  }
  const double n = static_cast<double>(measured.size());
  return std::sqrt(sum2 / n - (sum / n) * (sum / n));
}

// Byte for byte, not to a tolerance: README promises the shipped files are exactly the
// generator's output with the default seed, and on the project's platform (Debian 12, x86-64 at
// its baseline ISA so no FMA contraction, GCC 12, glibc's libm) the same seed gives the same
// doubles; measured, all 14 files regenerate byte-identical. A tolerance (it was 1e-9
// relative) would let a real change of the generator below it pass, and the 8-digit rounding of
// the manoeuvres cannot hide a last-bit change at a rounding boundary anyway. Another platform
// (other libm, FMA) may differ in the last digits: regenerate there rather than loosen this.
TEST_F(GeneratedDatasets, ShippedFilesAreByteIdenticalToTheGeneratorsOutputWithTheDefaultSeed) {
  std::set<std::string> generated;
  for (const GeneratedFile& f : report_->files) {
    generated.insert(f.name);
    ExpectSameBytes(kShippedDir + "/" + f.name, f.path, f.name);
  }
  // And the folder ships no stale CSV file that the generator no longer writes.
  for (const fs::path& sub : {fs::path(kShippedDir), fs::path(kShippedDir) / "manoeuvres"}) {
    for (const auto& entry : fs::directory_iterator(sub)) {
      if (entry.path().extension() != ".csv") continue;
      const std::string rel = fs::relative(entry.path(), kShippedDir).generic_string();
      EXPECT_TRUE(generated.count(rel)) << rel << " is shipped but not generated";
    }
  }
  EXPECT_EQ(generated.size(), 14u);
}

TEST(Datasets, ShippedTotalStaysUnderTenMegabytes) {
  std::uintmax_t total = 0;
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kShippedDir)) {
    if (!entry.is_regular_file()) continue;
    if (entry.path().extension() == ".csv") ++files;
    total += entry.file_size();
  }
  EXPECT_GE(files, 14);
  EXPECT_LT(total, 10u * 1000 * 1000);
}

TEST_F(SteadyDatasets, EveryFileStartsWithAProvenanceHeaderNamingGeneratorSeedAndShip) {
  ASSERT_EQ(report_->files.size(), 4u);
  for (const GeneratedFile& f : report_->files) {
    const train::Table t = train::ReadCsv(f.path);
    ASSERT_GE(t.comments().size(), 5u) << f.name;
    EXPECT_NE(t.comments()[0].find("propsense datasets generate"), std::string::npos) << f.name;
    EXPECT_NE(t.comments()[1].find("ferry.json"), std::string::npos) << f.name;
    EXPECT_NE(t.comments()[1].find("seed 20261214"), std::string::npos) << f.name;
    EXPECT_NE(t.comments()[1].find(std::to_string(f.stream_seed)), std::string::npos) << f.name;
    bool noise = false, split = false;
    for (const std::string& c : t.comments()) {
      noise = noise || c.rfind(" noise:", 0) == 0;
      split = split || c.rfind(" split:", 0) == 0;
    }
    EXPECT_TRUE(noise && split) << f.name;
  }
}

TEST_F(SteadyDatasets, TowingTankResistanceRisesWithSpeedAndAtHighSpeedWithDisplacement) {
  const train::Table& t = Generated("towing_tank.csv");
  EXPECT_EQ(t.num_rows(), 15 * 29);
  const Eigen::VectorXd d = Col(t, "displacement_t"), u = Col(t, "true_ship_speed_mps"),
                        r = Col(t, "true_hull_resistance_n");
  std::map<double, std::vector<std::pair<double, double>>> by_displacement;
  for (Eigen::Index i = 0; i < t.num_rows(); ++i) by_displacement[d[i]].push_back({u[i], r[i]});
  ASSERT_EQ(by_displacement.size(), 15u);
  EXPECT_EQ(by_displacement.begin()->first, 16500.0);
  EXPECT_EQ(by_displacement.rbegin()->first, 23500.0);
  for (const auto& [delta, curve] : by_displacement) {
    for (std::size_t i = 1; i < curve.size(); ++i) {
      EXPECT_GT(curve[i].first, curve[i - 1].first);
      EXPECT_GT(curve[i].second, curve[i - 1].second) << delta << " t at " << curve[i].first;
    }
  }
  // Heavier means more resistance at every speed from 3 m/s up and at every displacement step
  // (the seed's Fig. 7 ordering; the loading-condition table of ferry.json).
  for (auto it = std::next(by_displacement.begin()); it != by_displacement.end(); ++it) {
    const auto& lighter = std::prev(it)->second;
    for (std::size_t i = 0; i < it->second.size(); ++i) {
      if (it->second[i].first < 3.0) continue;
      EXPECT_GT(it->second[i].second, lighter[i].second) << it->first << " t, " << lighter[i].first;
    }
  }
}

TEST_F(SteadyDatasets, TowingTankTruthIsTheDirectHoltropMennenSumAtEveryDisplacement) {
  const train::Table& t = Generated("towing_tank.csv");
  const Eigen::VectorXd d = Col(t, "displacement_t"), u = Col(t, "true_ship_speed_mps"),
                        r = Col(t, "true_hull_resistance_n");
  const HoltropMennenOptions method;  // the ship's tabulated model uses the defaults
  for (Eigen::Index i = 0; i < t.num_rows(); i += 7) {
    const HoltropMennenInput input =
        MakeHoltropMennenInput(config_->hull, config_->hull.AtDisplacement(d[i]));
    const double direct = ComputeHoltropMennen(input, u[i], method).total_n;
    EXPECT_NEAR(r[i] / direct, 1.0, 1e-3) << d[i] << " t, " << u[i] << " m/s";
  }
}

TEST_F(SteadyDatasets, MeasurementErrorsHaveTheStatedStandardDeviation) {
  const DatasetOptions o;
  const train::Table& tank = Generated("towing_tank.csv");
  const double z_r = NormalisedErrorStd(Col(tank, "hull_resistance_n"),
                                        Col(tank, "true_hull_resistance_n"), o.towing_tank.resistance);
  // 435 samples: the sample standard deviation of unit normals is 1 +- 0.034 (1 sigma).
  EXPECT_NEAR(z_r, 1.0, 0.15);
  const train::Table& ow = Generated("open_water.csv");
  EXPECT_NEAR(NormalisedErrorStd(Col(ow, "kt"), Col(ow, "true_kt"), o.open_water.kt), 1.0, 0.2);
  EXPECT_NEAR(NormalisedErrorStd(Col(ow, "kq"), Col(ow, "true_kq"), o.open_water.kq), 1.0, 0.2);
  const train::Table& st = Generated("sea_trials.csv");
  EXPECT_NEAR(NormalisedErrorStd(Col(st, "ship_speed_mps"), Col(st, "true_ship_speed_mps"),
                                 o.sea_trials.ship_speed),
              1.0, 0.2);
  EXPECT_NEAR(NormalisedErrorStd(Col(st, "engine_torque_nm"), Col(st, "true_engine_torque_nm"),
                                 o.sea_trials.shaft_torque),
              1.0, 0.2);
}

TEST_F(SteadyDatasets, OpenWaterTruthIsTheBSeriesAndEfficiencyPeaksBelowZeroThrust) {
  ASSERT_EQ(config_->propeller_kind, PropellerModelKind::kBSeries);
  const BSeriesOpenWater b_series(config_->b_series);
  const train::Table& t = Generated("open_water.csv");
  const Eigen::VectorXd p = Col(t, "pitch_ratio"), j = Col(t, "true_advance_ratio"),
                        kt = Col(t, "true_kt"), kq = Col(t, "true_kq"), eta = Col(t, "true_eta0");
  std::map<double, std::vector<Eigen::Index>> lines;
  for (Eigen::Index i = 0; i < t.num_rows(); ++i) {
    EXPECT_NEAR(kt[i], b_series.Kt(j[i], p[i]), 1e-12);
    EXPECT_NEAR(kq[i], b_series.Kq(j[i], p[i]), 1e-12);
    lines[p[i]].push_back(i);
  }
  EXPECT_EQ(lines.size(), 10u);
  for (const auto& [pitch, rows] : lines) {
    const double j_zero = b_series.AdvanceRatioAtKt(pitch, 0.0);
    const Eigen::Index last = rows.back();
    EXPECT_LT(j[last], j_zero);                // the test stops before thrust vanishes ...
    EXPECT_GT(j[last] + 0.05, j_zero);         // ... within one step of it
    const auto peak = std::max_element(rows.begin(), rows.end(),
                                       [&](Eigen::Index a, Eigen::Index b) { return eta[a] < eta[b]; });
    EXPECT_LT(j[*peak], j_zero) << "P/D " << pitch;
    EXPECT_GT(j[*peak], 0.5 * j_zero) << "P/D " << pitch;
    EXPECT_GT(eta[*peak], 0.4);
    EXPECT_LT(eta[*peak], 0.8);
  }
}

TEST_F(SteadyDatasets, SeaTrialPowerBalanceHoldsThroughTheOpenWaterAndShaftEfficiencies) {
  const BSeriesOpenWater b_series(config_->b_series);
  // Full scale: the ITTC-78 increments of K_T (per unit P/D) and K_Q (ITTC 7.5-02-03-01.4),
  // and behind the hull the torque over eta_R (Holtrop-Mennen), as ferry.json states.
  ASSERT_TRUE(config_->scale_correction.has_value());
  const Ittc78ScaleCorrection scale = ComputeIttc78ScaleCorrection(
      *config_->scale_correction, config_->b_series.diameter_m, config_->b_series.blade_count);
  const PiecewiseLinear eta_r_table = RelativeRotativeEfficiencyTable(*config_);
  ASSERT_FALSE(eta_r_table.x.empty());
  const train::Table& t = Generated("sea_trials.csv");
  const double d = config_->b_series.diameter_m;
  const double gear = config_->shaft.gear_ratio;
  const HoltropMennenOptions method;
  double sum_rel = 0.0, sum_rel2 = 0.0;
  int nominal = 0;
  for (Eigen::Index i = 0; i < t.num_rows(); ++i) {
    if (t.Column("external_force_flag")[i] != 0.0) continue;
    ++nominal;
    const double u = t.Column("true_ship_speed_mps")[i];
    const double n = t.Column("true_shaft_speed_rps")[i];
    const double pitch = t.Column("true_pitch_ratio")[i];
    const double w = t.Column("true_wake_fraction")[i];
    const double thrust_deduction = t.Column("true_thrust_deduction")[i];
    const double q_engine = t.Column("true_engine_torque_nm")[i];
    const double j = (1.0 - w) * u / (n * d);  // seed eq. 12 and Table 2
    const double eta_h = (1.0 - thrust_deduction) / (1.0 - w);  // Table 2: hull efficiency
    const double kt = b_series.Kt(j, pitch) + scale.kt_increment_per_pitch * pitch;
    const double kq = b_series.Kq(j, pitch) + scale.kq_increment;
    const double eta_0 = j * kt / (2.0 * kPi * kq);              // Table 2: open water
    const double eta_r = eta_r_table.Evaluate(t.Column("displacement_t")[i]);
    const double q_prop = kq / eta_r * config_->hull.water_density_kgpm3 * std::pow(d, 5) * n *
                          n;                                      // seed eq. 14, behind the hull
    const double eta_s = q_prop / (gear * q_engine);             // Table 2: shaft efficiency
    const double eta_t = eta_h * eta_0 * eta_r * eta_s;          // Table 2 with eta_R
    const HoltropMennenInput input = MakeHoltropMennenInput(
        config_->hull, config_->hull.AtDisplacement(t.Column("displacement_t")[i]));
    const double r = ComputeHoltropMennen(input, u, method).total_n;
    // Seed eq. 17 with T_ext = 0: P_B eta_T = R u (independent route: HM direct, B-series).
    EXPECT_NEAR(t.Column("true_brake_power_w")[i] * eta_t / (r * u), 1.0, 1e-3) << "row " << i;
    EXPECT_NEAR(t.Column("true_total_efficiency")[i], eta_t, 1e-3 * eta_t);
    // Measured brake power against the same balance: within the noise of the torque meter.
    const double rel = t.Column("brake_power_w")[i] * eta_t / (r * u) - 1.0;
    sum_rel += rel;
    sum_rel2 += rel * rel;
    EXPECT_LT(std::abs(rel), 0.06) << "row " << i;  // > 5 sigma of 1 % torque + 0.05 m/s
  }
  ASSERT_GT(nominal, 100);
  EXPECT_LT(std::abs(sum_rel / nominal), 0.005);           // no bias
  EXPECT_LT(std::sqrt(sum_rel2 / nominal), 0.03);          // scatter of the stated noise
  EXPECT_GT(std::sqrt(sum_rel2 / nominal), 0.005);         // and there is noise
}

TEST_F(SteadyDatasets, ExternalForceRowsNeedMorePowerAndShowMoreResistanceThanNominal) {
  const train::Table& t = Generated("sea_trials.csv");
  const Eigen::VectorXd flag = Col(t, "external_force_flag"), d = Col(t, "displacement_t"),
                        h = Col(t, "handle"), u = Col(t, "true_ship_speed_mps"),
                        pb = Col(t, "true_brake_power_w"), r = Col(t, "true_hull_resistance_n"),
                        r_calm = Col(t, "true_calm_water_resistance_n"),
                        r_meas = Col(t, "hull_resistance_n"), f = Col(t, "true_external_force_n");
  int flagged = 0;
  double excess_ratio = 0.0;
  for (Eigen::Index i = 0; i < t.num_rows(); ++i) {
    if (flag[i] == 0.0) {
      EXPECT_EQ(f[i], 0.0);
      continue;
    }
    ++flagged;
    EXPECT_LT(f[i], 0.0);
    // The calm row of the same handle and displacement is the row before.
    ASSERT_GT(i, 0);
    ASSERT_EQ(flag[i - 1], 0.0);
    ASSERT_EQ(h[i - 1], h[i]);
    ASSERT_EQ(d[i - 1], d[i]);
    EXPECT_LT(u[i], u[i - 1]);  // same handle, slower in a head wind
    // Nominal P_B(u, m) at this speed from the calm rows of this displacement (linear between
    // the neighbouring calm points): the flagged point needs more.
    double below_u = -1, below_p = 0, above_u = 1e9, above_p = 0;
    for (Eigen::Index k = 0; k < t.num_rows(); ++k) {
      if (flag[k] != 0.0 || d[k] != d[i]) continue;
      if (u[k] <= u[i] && u[k] > below_u) below_u = u[k], below_p = pb[k];
      if (u[k] > u[i] && u[k] < above_u) above_u = u[k], above_p = pb[k];
    }
    if (below_u > 0 && above_u < 1e9) {
      const double nominal = below_p + (above_p - below_p) * (u[i] - below_u) / (above_u - below_u);
      EXPECT_GT(pb[i], nominal) << "row " << i;
    }
    // The trial implies more than the calm-water resistance at its speed, by -T_ext.
    EXPECT_NEAR(r[i] - r_calm[i], -f[i], 1e-6 * r[i]);
    excess_ratio += r_meas[i] / r_calm[i];
  }
  ASSERT_GE(flagged, 40);
  EXPECT_GT(excess_ratio / flagged, 1.05);  // f is drawn in [0.05, 0.20)
}

TEST_F(SteadyDatasets, EngineMapFollowsTheEngineModelAndSeedEquationEighteen) {
  const train::Table& t = Generated("engine_map.csv");
  const DieselEngine engine(config_->engine);
  const DieselEngineParameters& e = config_->engine;
  // C of seed eq. 18 from the engine geometry: pi b^2 s z / (4 k), k = 2 for four-stroke.
  const double c = kPi * e.bore_m * e.bore_m * e.stroke_m * e.cylinder_count /
                   (4.0 * (e.strokes_per_cycle == 4 ? 2.0 : 1.0));
  for (Eigen::Index i = 0; i < t.num_rows(); ++i) {
    const double n = t.Column("true_engine_speed_rps")[i];
    const double q = t.Column("true_brake_torque_nm")[i];
    const double pb = t.Column("true_brake_power_w")[i];
    EXPECT_NEAR(pb, 2.0 * kPi * n * q, 1e-9 * pb);
    EXPECT_NEAR(pb, c * t.Column("true_mean_effective_pressure_pa")[i] * n, 1e-9 * pb);
    EXPECT_LE(q, engine.TorqueLimit(n) * (1 + 1e-12));
    // Willans line b (P_B + FMEP C n), FMEP = f0 + f1 2 s n, through SFOC_MCR at MCR.
    const double fmep = [&](double speed) {
      return e.friction_mep_pa + e.friction_mep_pa_per_mps * 2.0 * e.stroke_m * speed;
    }(n);
    const double rated_friction = (e.friction_mep_pa + e.friction_mep_pa_per_mps * 2.0 *
                                                           e.stroke_m * e.rated_speed_rps) *
                                  c * e.rated_speed_rps;
    const double b = e.sfoc_baseline_kg_per_j * e.rated_power_w / (e.rated_power_w + rated_friction);
    const double fuel = b * (pb + fmep * c * n);
    EXPECT_NEAR(t.Column("true_fuel_flow_kgps")[i], fuel, 1e-9 * fuel);
    // Along a speed line, more fuel gives more torque (the map Q(F, n) of seed eq. 19 exists).
    if (i > 0 && t.Column("true_engine_speed_rps")[i - 1] == n) {
      EXPECT_GT(t.Column("true_fuel_flow_kgps")[i], t.Column("true_fuel_flow_kgps")[i - 1]);
      EXPECT_GT(q, t.Column("true_brake_torque_nm")[i - 1]);
    }
  }
  // Q(F, n) depends on n: at equal fuel flow a faster engine gives less torque (more of the
  // fuel goes into friction and the power is spread over more revolutions).
  const double n_hi = config_->engine.rated_speed_rps, n_lo = 0.7 * n_hi;
  const double fuel = engine.FuelFlow(2.0e6, n_lo, 0.0);
  const double pb_hi = fuel / engine.IndicatedFuelConsumption() - engine.FrictionPower(n_hi);
  const double q_hi = pb_hi / (2.0 * kPi * n_hi), q_lo = 2.0e6 / (2.0 * kPi * n_lo);
  EXPECT_LT(q_hi, q_lo);
  EXPECT_LT(pb_hi, 2.0e6);  // and less power: the friction power rises with speed
}

TEST_F(SteadyDatasets, HeldOutDisplacementsAreTestRowsOnlyInEverySteadyFile) {
  for (const char* name : {"towing_tank.csv", "sea_trials.csv"}) {
    const train::Table& t = Generated(name);
    const std::vector<std::string>& split = t.TextColumn("split");
    std::map<std::string, int> counts;
    for (Eigen::Index i = 0; i < t.num_rows(); ++i) {
      const double d = t.Column("displacement_t")[i];
      const bool held_out = d == 18000.0 || d == 21500.0;
      EXPECT_EQ(split[static_cast<std::size_t>(i)] == "test", held_out) << name << " row " << i;
      ++counts[split[static_cast<std::size_t>(i)]];
    }
    EXPECT_GT(counts["train"], counts["validation"]) << name;
    EXPECT_GT(counts["validation"], 0) << name;
    EXPECT_GT(counts["test"], 0) << name;
  }
  const train::Table& ow = Generated("open_water.csv");
  for (Eigen::Index i = 0; i < ow.num_rows(); ++i) {
    const double p = ow.Column("pitch_ratio")[i];
    EXPECT_EQ(ow.TextColumn("split")[static_cast<std::size_t>(i)] == "test",
              std::abs(p - 0.8) < 1e-9 || std::abs(p - 1.2) < 1e-9);
  }
}

TEST_F(GeneratedDatasets, ManoeuvresUseTheSimulateLogColumnsAndRespondToTheDemand) {
  Scenario probe;
  probe.name = "probe";
  probe.mode = CombinatorMode::kSetSpeed;
  probe.command = TimeProfile{6.0, {}};
  probe.displacement_t = 20000.0;
  probe.duration_s = 1.0;
  probe.step_s = 0.05;
  probe.log_period_s = 1.0;
  std::vector<std::string> expected = Simulate(*config_, probe, {}).log.column_names();
  expected.push_back("split");
  const DatasetOptions defaults;
  std::set<double> displacements;
  for (const ManoeuvreSpec& spec : defaults.manoeuvres.trials) {
    const train::Table& t = Generated("manoeuvres/" + spec.name + ".csv");
    displacements.insert(spec.displacement_t);
    EXPECT_EQ(t.column_names(), expected) << spec.name;
    ASSERT_GE(t.comments().size(), 4u) << spec.name;
    EXPECT_NE(t.comments()[1].find("seed 20261214"), std::string::npos) << spec.name;
    EXPECT_NE(t.comments()[3].find(ToString(spec.mode)), std::string::npos) << spec.name;
    EXPECT_EQ(t.num_rows(), 901) << spec.name;
    const Eigen::VectorXd u = Col(t, "state_ship_speed_mps");
    // Demand up at 30 s, down at 450 s: faster just before 450 s than at 30 s, slower at the end.
    EXPECT_GT(u[449], u[30] + 1.0) << spec.name;
    EXPECT_LT(u[900], u[449]) << spec.name;
    EXPECT_EQ(t.TextColumn("split").front(), spec.split);
    const bool intermediate = spec.displacement_t == 18000.0 || spec.displacement_t == 21500.0;
    EXPECT_EQ(spec.split, intermediate ? "validation" : "train");
    // Measured minus true ship speed: the speed-log noise of the ship file.
    const double sigma = config_->sensors.noise_std[static_cast<int>(SensorId::kShipSpeed)];
    const Eigen::VectorXd e = Col(t, "meas_ship_speed_mps") - Col(t, "true_ship_speed_mps");
    const double rms = std::sqrt(e.squaredNorm() / static_cast<double>(e.size()));
    EXPECT_NEAR(rms, sigma, 0.25 * sigma + 1e-6) << spec.name;
  }
  EXPECT_EQ(displacements, (std::set<double>{16500.0, 18000.0, 20000.0, 21500.0, 23500.0}));
}

// ---- independence of streams, options ---------------------------------------------------------

TEST(Datasets, RegeneratingOneFileOrChangingAnotherFilesGridLeavesAFileUnchanged) {
  const ShipConfig config = LoadShipConfig(kShipFile);
  const fs::path dir = fs::temp_directory_path() /
                       ("propsense_datasets_streams_" + std::to_string(::getpid()));
  DatasetOptions a;
  a.out_dir = dir.string();
  a.files = {DatasetFile::kTowingTank, DatasetFile::kOpenWater};
  DatasetOptions b = a;
  b.files = {DatasetFile::kOpenWater};
  b.towing_tank.speeds_mps = {3.0};  // not generated anyway
  b.open_water.pitch_ratios.push_back(1.35);  // changes this file only
  DatasetOptions only_tank = a;
  only_tank.files = {DatasetFile::kTowingTank};
  only_tank.open_water.advance_ratio_step = 0.1;
  const DatasetReport ra = GenerateDatasets(config, a);
  const DatasetReport rb = GenerateDatasets(config, only_tank);
  ASSERT_EQ(ra.files.size(), 2u);
  ASSERT_EQ(rb.files.size(), 1u);
  EXPECT_EQ(train::FormatCsv(ra.files[0].table), train::FormatCsv(rb.files[0].table));
  const DatasetReport rc = GenerateDatasets(config, b);
  // The first ten pitch lines of open water are unchanged by the extra line at the end.
  const train::Table& ow_a = ra.files[1].table;
  const train::Table& ow_c = rc.files[0].table;
  ASSERT_GT(ow_c.num_rows(), ow_a.num_rows());
  for (Eigen::Index i = 0; i < ow_a.num_rows(); ++i) {
    EXPECT_EQ(ow_a.Column("kt")[i], ow_c.Column("kt")[i]);
  }
  // Another seed changes the measurements but not the truth.
  DatasetOptions other_seed = only_tank;
  other_seed.seed = 7;
  const DatasetReport rd = GenerateDatasets(config, other_seed);
  const train::Table& t0 = rb.files[0].table;
  const train::Table& t1 = rd.files[0].table;
  EXPECT_EQ(t0.Column("true_hull_resistance_n"), t1.Column("true_hull_resistance_n"));
  EXPECT_NE(t0.Column("hull_resistance_n"), t1.Column("hull_resistance_n"));
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST(Datasets, InvalidOptionsNameTheField) {
  DatasetOptions o;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("out_dir"), std::string::npos) << error;
  o.out_dir = "/tmp/x";
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.validation_every = 1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("validation_every"), std::string::npos) << error;
  o.validation_every = 5;
  o.sea_trials.fuel_flow.relative = -0.01;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("sea_trials.fuel_flow.relative"), std::string::npos) << error;
  o.sea_trials.fuel_flow.relative = 0.005;
  o.manoeuvres.trials[0].mode = CombinatorMode::kEconomy;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("manoeuvres.trials[0].mode"), std::string::npos) << error;
  EXPECT_THROW(GenerateDatasets(LoadShipConfig(kShipFile), DatasetOptions()), InputError);
}

TEST(Datasets, DisplacementOutsideTheLoadingConditionsIsAnInputError) {
  DatasetOptions o;
  o.out_dir = (fs::temp_directory_path() / "propsense_datasets_never_written").string();
  o.displacements_t = {16500.0, 30000.0};
  try {
    GenerateDatasets(LoadShipConfig(kShipFile), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("30000"), std::string::npos) << e.what();
  }
}

// ---- describe ---------------------------------------------------------------------------------

TEST(Datasets, UnitsAreParsedFromColumnNameSuffixes) {
  EXPECT_EQ(UnitOfColumn("ship_speed_mps"), "m/s");
  EXPECT_EQ(UnitOfColumn("meas_shaft_speed_rps"), "rev/s");
  EXPECT_EQ(UnitOfColumn("hull_resistance_n"), "N");
  EXPECT_EQ(UnitOfColumn("engine_torque_nm"), "N m");
  EXPECT_EQ(UnitOfColumn("brake_power_w"), "W");
  EXPECT_EQ(UnitOfColumn("displacement_t"), "t");
  EXPECT_EQ(UnitOfColumn("time_s"), "s");
  EXPECT_EQ(UnitOfColumn("fuel_flow_kgps"), "kg/s");
  EXPECT_EQ(UnitOfColumn("mean_effective_pressure_pa"), "Pa");
  EXPECT_EQ(UnitOfColumn("pitch_control_per_s"), "1/s");
  EXPECT_EQ(UnitOfColumn("external_force_flag"), "flag");
  EXPECT_EQ(UnitOfColumn("true_pitch_ratio"), "-");
  EXPECT_EQ(UnitOfColumn("kt"), "-");
  EXPECT_EQ(UnitOfColumn("fault_shaft_speed_sensor_offset"), "rev/s");
  EXPECT_EQ(UnitOfColumn("friction_viscous_nm_per_rps"), "N m s");
  EXPECT_EQ(UnitOfColumn("mystery"), "");
}

TEST(Datasets, DescribeTableGivesRangesMeansAndSplitCounts) {
  const train::Table t = train::ParseCsv(
      "# a comment\nship_speed_mps,hull_resistance_n,split\n1,10,train\n3,30,test\n2,nan,train\n",
      "mem.csv", [] {
        train::CsvReadOptions o;
        o.allow_non_finite = true;
        return o;
      }());
  const TableDescription d = DescribeTable(t);
  EXPECT_EQ(d.rows, 3);
  ASSERT_EQ(d.columns.size(), 3u);
  EXPECT_EQ(d.columns[0].unit, "m/s");
  EXPECT_EQ(d.columns[0].min, 1.0);
  EXPECT_EQ(d.columns[0].max, 3.0);
  EXPECT_EQ(d.columns[0].mean, 2.0);
  EXPECT_EQ(d.columns[1].finite, 2);
  EXPECT_EQ(d.columns[1].mean, 20.0);
  EXPECT_TRUE(d.columns[2].text);
  ASSERT_EQ(d.columns[2].counts.size(), 2u);
  EXPECT_EQ(d.columns[2].counts[0], (std::pair<std::string, long>{"train", 2}));
  EXPECT_EQ(d.columns[2].counts[1], (std::pair<std::string, long>{"test", 1}));
  const std::string text = d.ToText();
  EXPECT_NE(text.find("mem.csv: 3 rows, 3 columns"), std::string::npos) << text;
  EXPECT_NE(text.find("# a comment"), std::string::npos) << text;
  EXPECT_NE(text.find("(1 not finite)"), std::string::npos) << text;
  EXPECT_NE(text.find("train 2, test 1"), std::string::npos) << text;
}

// A header-only file has no range: the description says so instead of printing 0 0 0.
TEST(Datasets, DescribeTableOfAHeaderOnlyFilePrintsNoRange) {
  const TableDescription d = DescribeTable(train::ParseCsv("ship_speed_mps,hull_resistance_n\n", "empty.csv"));
  EXPECT_EQ(d.rows, 0);
  ASSERT_EQ(d.columns.size(), 2u);
  EXPECT_EQ(d.columns[0].finite, 0);
  const std::string text = d.ToText();
  EXPECT_NE(text.find("empty.csv: 0 rows, 2 columns"), std::string::npos) << text;
  std::istringstream lines(text);
  std::string line;
  int described = 0;
  while (std::getline(lines, line)) {
    if (line.find("ship_speed_mps") == std::string::npos && line.find("hull_resistance_n") == std::string::npos) continue;
    ++described;
    EXPECT_EQ(line.find('0'), std::string::npos) << line;  // no invented min/max/mean of 0
    EXPECT_NE(line.find(" - "), std::string::npos) << line;
  }
  EXPECT_EQ(described, 2);
}

}  // namespace
}  // namespace propsense::plant
