// The study on the shipped datasets (quick form): every sensor, displacement, model and loop is
// present and finite, the numbers are referenced to the truth, and the same seed gives the
// same numbers.
#include "propsense/plant/study/study.h"

#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "propsense/plant/study/report.h"
#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

StudyOptions Shipped() {
  StudyOptions o;
  const std::string root = PROPSENSE_SOURCE_DIR;
  o.data_dir = root + "/datasets";
  o.ship_file = root + "/datasets/ships/ferry.json";
  o.conventional_file = root + "/models/conventional.json";
  o.scenario_file = root + "/datasets/scenarios/speed_step_full_load.json";
  return StudyOptions::Quick(o);
}

TEST(RunStudy, QuickStudyOnTheShippedDatasetsIsCompleteFiniteAndTruthReferencedSlow) {
  const StudyResult r = RunStudy(Shipped());
  ASSERT_EQ(r.sensors.sensors.size(), StudySensorSpecs().size());
  for (const TrainedSensor& s : r.sensors.sensors) {
    EXPECT_GT(s.test.test_rows, 0) << s.spec.name;
    EXPECT_TRUE(std::isfinite(s.test.rmse) && std::isfinite(s.test.r_squared)) << s.spec.name;
    if (s.spec.name == "wake_fraction" || s.spec.name == "thrust_deduction") {
      // The true factors vary by less than 0.01 over the held-out rows, so R^2 says little;
      // the level is what matters (the conventional fit's t is 0.07 off the truth).
      EXPECT_LT(s.test.rmse, 0.03) << s.spec.name;
    } else {
      // A sensor that learned nothing has R^2 near 0; even 300 epochs of one start do better.
      EXPECT_GT(s.test.r_squared, 0.5) << s.spec.name;
    }
  }
  EXPECT_GT(r.sensors.factors.derived_rows, r.sensors.factors.trial_rows / 2);
  const std::size_t nd = r.options.displacements_t.size();
  EXPECT_EQ(r.static_resistance.size(), 2 * (nd + r.options.static_held_out_t.size()));
  ASSERT_EQ(r.trainer_comparison.size(), 3u);
  EXPECT_EQ(r.trajectories.size(), nd * (StudyPlantVariants().size() - 1) * 2);
  for (const TrajectoryRow& t : r.trajectories) {
    EXPECT_TRUE(std::isfinite(t.speed_rmse_mps) && std::isfinite(t.resistance_rmse_n) &&
                std::isfinite(t.steady_speed_error_mps))
        << t.model << " " << t.loop << " " << t.displacement_t;
    EXPECT_GT(t.truth_final_speed_mps, 5.0);  // the true ship made the step
  }
  // Truth-referenced: at the displacement it was fitted at, the conventional law is close to
  // the truth; in ballast it is not, and the neural R(u, Δ) is closer than it.
  auto find = [&](double d, const std::string& model) {
    for (const StaticResistanceRow& s : r.static_resistance) {
      if (s.displacement_t == d && s.model == model) return s;
    }
    ADD_FAILURE() << "no static row " << d << " " << model;
    return StaticResistanceRow{};
  };
  // 0.08, not 0.03: the law is fitted with c_i >= 0 (issue 10), and a cubic with non-negative
  // terms cannot follow the Holtrop–Mennen curve's low-speed shape; its worst point at full load
  // is about 7 % at 3 m/s, within 3 % from 4 m/s up.
  EXPECT_LT(find(23500, "conventional").max_relative_error, 0.08);
  EXPECT_GT(find(16500, "conventional").max_relative_error, find(16500, "neural").max_relative_error);
  ASSERT_EQ(r.trajectory_logs.size(), 2u);
  EXPECT_EQ(r.trajectory_logs[0].names.size(), 1 + 2 * (StudyPlantVariants().size() - 1));
  std::vector<std::string> stages;
  for (const StageTime& s : r.stages) stages.push_back(s.name);
  EXPECT_EQ(stages, (std::vector<std::string>{"inputs", "virtual sensors", "trainer comparison",
                                              "static resistance", "simulations"}));
}

TEST(RunStudy, SameSeedGivesTheSameNumbersSlow) {
  StudyOptions o = Shipped();
  o.displacements_t = {16500};
  o.figure_full_load_t = 16500;
  o.scenario_duration_s = 120.0;
  auto numbers = [&](int threads) {
    o.threads = threads;
    nlohmann::json j = nlohmann::json::parse(StudySummaryJson(RunStudy(o)));
    j.erase("stages");  // wall times: the only numbers that differ between runs
    return j.dump();
  };
  const std::string first = numbers(1);
  EXPECT_EQ(first, numbers(2));
}

// The study's seed reaches the sensors' training (it once set only the scenarios' noise): a
// different seed trains different sensors.
TEST(RunStudy, TheSeedReachesTheSensorTrainingSlow) {
  StudyOptions o = Shipped();
  o.displacements_t = {16500};
  o.figure_full_load_t = 16500;
  o.scenario_duration_s = 60.0;
  const StudyResult first = RunStudy(o);
  o.seed = 2;
  const StudyResult second = RunStudy(o);
  ASSERT_EQ(first.sensors.sensors.size(), second.sensors.sensors.size());
  for (std::size_t i = 0; i < first.sensors.sensors.size(); ++i) {
    EXPECT_NE(first.sensors.sensors[i].test.rmse, second.sensors.sensors[i].test.rmse)
        << first.sensors.sensors[i].spec.name;
  }
}

TEST(StudyOptions, NameTheBadFieldAndAnInputOutsideTheShip) {
  StudyOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.displacements_t = {16500};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("figure_ballast_t"), std::string::npos) << error;
  o = Shipped();
  o.displacements_t = {16500, 23500, 30000};
  try {
    RunStudy(o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("30000"), std::string::npos) << e.what();
  }
  o = Shipped();
  o.data_dir = "/nonexistent/propsense-data";
  try {
    RunStudy(o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/propsense-data"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace propsense::plant
