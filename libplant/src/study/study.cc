#include "propsense/plant/study/study.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>

#include "internal/param_check.h"
#include "propsense/plant/simulation/open_loop.h"
#include "propsense/plant/simulation/simulator.h"
#include "propsense/plant/study/neural_components.h"
#include "propsense/train/error.h"
#include "propsense/train/parallel.h"

namespace propsense::plant {
namespace {

using Clock = std::chrono::steady_clock;

// The columns every trajectory is compared on.
const std::vector<std::string>& TrajectoryColumns() {
  static const std::vector<std::string> c = {"time_s",          "ship_speed_mps",
                                             "hull_resistance_n", "shaft_speed_rps",
                                             "pitch_ratio",     "total_brake_power_w"};
  return c;
}

// A simulate log's true trajectory at every `every`-th row, in TrajectoryColumns().
train::Table FromSimulationLog(const train::Table& log, Eigen::Index every) {
  const char* source[] = {"time_s",          "state_ship_speed_mps", "hull_resistance_n",
                          "state_shaft_speed_rps", "state_pitch_ratio", "total_brake_power_w"};
  const Eigen::Index rows = (log.num_rows() + every - 1) / every;
  Eigen::MatrixXd v(rows, 6);
  for (int c = 0; c < 6; ++c) {
    const auto column = log.Column(source[c]);
    for (Eigen::Index r = 0; r < rows; ++r) v(r, c) = column(r * every);
  }
  return train::Table(TrajectoryColumns(), v);
}

train::Table FromOpenLoop(const train::Table& replay) {
  const char* source[] = {"time_s",          "ship_speed_mps", "hull_resistance_n",
                          "shaft_speed_rps", "pitch_ratio",    "total_brake_power_w"};
  Eigen::MatrixXd v(replay.num_rows(), 6);
  for (int c = 0; c < 6; ++c) v.col(c) = replay.Column(source[c]);
  return train::Table(TrajectoryColumns(), v);
}

TrajectoryRow Compare(const train::Table& model, const train::Table& truth, double steady_window_s) {
  TrajectoryRow row;
  const Eigen::Index n = std::min(model.num_rows(), truth.num_rows());
  const auto u = model.Column("ship_speed_mps"), u_true = truth.Column("ship_speed_mps");
  const auto r = model.Column("hull_resistance_n"), r_true = truth.Column("hull_resistance_n");
  const auto p = model.Column("total_brake_power_w"), p_true = truth.Column("total_brake_power_w");
  const auto time = truth.Column("time_s");
  const double t_end = time(n - 1);
  double su = 0.0, sr = 0.0, sp = 0.0, steady = 0.0;
  int steady_count = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double du = u(k) - u_true(k), dr = r(k) - r_true(k);
    su += du * du;
    sr += dr * dr;
    sp += (p(k) - p_true(k)) * (p(k) - p_true(k));
    row.speed_max_abs_error_mps = std::max(row.speed_max_abs_error_mps, std::abs(du));
    row.resistance_max_abs_error_n = std::max(row.resistance_max_abs_error_n, std::abs(dr));
    if (time(k) >= t_end - steady_window_s) {
      steady += du;
      ++steady_count;
    }
  }
  row.speed_rmse_mps = std::sqrt(su / static_cast<double>(n));
  row.resistance_rmse_n = std::sqrt(sr / static_cast<double>(n));
  row.brake_power_rmse_w = std::sqrt(sp / static_cast<double>(n));
  row.steady_speed_error_mps = steady / std::max(steady_count, 1);
  row.final_speed_mps = u(n - 1);
  row.truth_final_speed_mps = u_true(n - 1);
  return row;
}

}  // namespace

StudyOptions StudyOptions::Quick(StudyOptions base) {
  base.training.restarts = 1;
  base.training.epochs = 300;
  base.displacements_t = {base.figure_ballast_t, base.figure_full_load_t};
  base.scenario_duration_s = 300.0;
  return base;
}

bool StudyOptions::IsValid(std::string* error) const {
  internal::ParamCheck c(error);
  c.Require(!data_dir.empty(), "data_dir", "must be given");
  c.Require(!ship_file.empty(), "ship_file", "must be given");
  c.Require(!conventional_file.empty(), "conventional_file", "must be given");
  c.Require(!scenario_file.empty(), "scenario_file", "must be given");
  c.Require(!displacements_t.empty() && displacements_t.size() <= 100, "displacements_t",
            "must list 1 to 100 displacements");
  for (double d : displacements_t) c.Positive("displacements_t[]", d);
  c.Require(std::is_sorted(displacements_t.begin(), displacements_t.end()) &&
                std::adjacent_find(displacements_t.begin(), displacements_t.end()) ==
                    displacements_t.end(),
            "displacements_t", "must increase");
  for (double d : static_held_out_t) c.Positive("static_held_out_t[]", d);
  c.Require(std::find(displacements_t.begin(), displacements_t.end(), figure_ballast_t) !=
                    displacements_t.end() &&
                std::find(displacements_t.begin(), displacements_t.end(), figure_full_load_t) !=
                    displacements_t.end(),
            "figure_ballast_t, figure_full_load_t", "must be among displacements_t");
  c.Positive("static_speed_step_mps", static_speed_step_mps);
  c.Require(static_min_speed_mps > 0.0 && static_max_speed_mps > static_min_speed_mps &&
                (static_max_speed_mps - static_min_speed_mps) / static_speed_step_mps <= 10000,
            "static_min_speed_mps, static_max_speed_mps",
            "need 0 < min < max and at most 10 000 grid steps");
  c.Require(scenario_duration_s >= 0.0 && scenario_duration_s <= 86400.0, "scenario_duration_s",
            "must be in [0, 86400]");
  c.Require(threads >= 0 && threads <= 256, "threads", "must be in [0, 256]");
  if (c.ok()) {
    std::string training_error;
    c.Require(training.IsValid(&training_error), "training", training_error);
  }
  return c.ok();
}

const train::Table& TrajectorySet::Get(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return tables[i];
  }
  throw InputError("trajectory '" + name + "' not recorded");
}

StudyResult RunStudy(const StudyOptions& options, const StudyProgress& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("study options: " + error);
  StudyResult result;
  result.options = options;
  auto stage_start = Clock::now();
  auto end_stage = [&](const std::string& name) {
    const auto now = Clock::now();
    result.stages.push_back({name, std::chrono::duration<double>(now - stage_start).count()});
    stage_start = now;
  };
  auto say = [&](const std::string& stage, const std::string& detail) {
    if (progress) progress(stage, detail);
  };

  // ---- inputs ----
  say("inputs", options.ship_file);
  const ShipConfig ship = LoadShipConfig(options.ship_file);
  const ConventionalModel conventional = LoadConventionalModel(options.conventional_file);
  Scenario scenario = LoadScenario(options.scenario_file);
  result.ship_name = ship.name;
  result.conventional_law = ToConventionalResistanceLaw(conventional);
  std::vector<double> every_displacement = options.displacements_t;
  every_displacement.insert(every_displacement.end(), options.static_held_out_t.begin(),
                            options.static_held_out_t.end());
  for (double d : every_displacement) {
    if (d < ship.hull.min_displacement_t() - 1e-9 || d > ship.hull.max_displacement_t() + 1e-9) {
      throw InputError("study: displacement " + std::to_string(d) + " t is outside " +
                       options.ship_file + "'s loading conditions");
    }
  }
  end_stage("inputs");

  // ---- virtual sensors ----
  // `seed` is the study's one seed (--seed): the sensors' training takes it as well.
  SensorTrainingOptions training = options.training;
  training.seed = options.seed;
  result.sensors = TrainStudySensors(
      options.data_dir, ship, training,
      [&](const std::string& name, int index, int count) {
        say("sensors", name + " (" + std::to_string(index + 1) + "/" + std::to_string(count) + ")");
      });
  end_stage("virtual sensors");
  say("sensors", "trainer comparison on the hull-resistance sensor");
  result.trainer_comparison = CompareTrainers(options.data_dir, training);
  end_stage("trainer comparison");

  // ---- static resistance, seed Fig. 7 ----
  say("static resistance", "R(u) at every displacement");
  {
    const std::unique_ptr<Ship> truth_ship = BuildShip(ship);
    const ConventionalResistance conventional_law(result.conventional_law);
    const NeuralResistance neural(result.sensors.Get("hull_resistance").model);
    for (double u = options.static_min_speed_mps;
         u <= options.static_max_speed_mps + 1e-9 * options.static_speed_step_mps;
         u += options.static_speed_step_mps) {
      result.static_speeds_mps.push_back(u);
    }
    std::vector<double> static_displacements = options.displacements_t;
    for (double d : options.static_held_out_t) {
      if (std::find(static_displacements.begin(), static_displacements.end(), d) ==
          static_displacements.end()) {
        static_displacements.push_back(d);
      }
    }
    std::sort(static_displacements.begin(), static_displacements.end());
    for (double d : static_displacements) {
      std::vector<std::vector<double>> curves(3);
      for (double u : result.static_speeds_mps) {
        curves[0].push_back(truth_ship->resistance->Resistance(u, d));
        curves[1].push_back(conventional_law.Resistance(u, d));
        curves[2].push_back(neural.Resistance(u, d));
      }
      const bool held_out = std::find(options.static_held_out_t.begin(),
                                      options.static_held_out_t.end(),
                                      d) != options.static_held_out_t.end();
      for (int m = 1; m <= 2; ++m) {
        StaticResistanceRow row;
        row.displacement_t = d;
        row.held_out = held_out;
        row.model = m == 1 ? "conventional" : "neural";
        double s = 0, s_below = 0, s_above = 0;
        int n_below = 0, n_above = 0;
        for (std::size_t k = 0; k < curves[0].size(); ++k) {
          const double e = curves[static_cast<std::size_t>(m)][k] - curves[0][k];
          const double rel = std::abs(e / curves[0][k]);
          s += e * e;
          row.max_relative_error = std::max(row.max_relative_error, rel);
          if (result.static_speeds_mps[k] < options.speed_split_mps) {
            s_below += e * e;
            ++n_below;
            row.max_relative_error_below = std::max(row.max_relative_error_below, rel);
          } else {
            s_above += e * e;
            ++n_above;
            row.max_relative_error_above = std::max(row.max_relative_error_above, rel);
          }
        }
        row.rmse_n = std::sqrt(s / static_cast<double>(curves[0].size()));
        row.rmse_below_n = n_below > 0 ? std::sqrt(s_below / n_below) : 0.0;
        row.rmse_above_n = n_above > 0 ? std::sqrt(s_above / n_above) : 0.0;
        result.static_resistance.push_back(row);
      }
      if (std::find(options.displacements_t.begin(), options.displacements_t.end(), d) !=
          options.displacements_t.end()) {
        result.static_curves_n.push_back(std::move(curves));
      }
    }
  }
  end_stage("static resistance");

  // ---- trajectories, seed Figs. 8-9 ----
  scenario.seed = options.seed;
  if (options.scenario_duration_s > 0.0) scenario.duration_s = options.scenario_duration_s;
  const PlantSources sources{&ship, &conventional, &result.sensors};
  const std::vector<PlantVariant>& variants = StudyPlantVariants();
  const int count = static_cast<int>(options.displacements_t.size());
  std::vector<std::vector<TrajectoryRow>> rows(static_cast<std::size_t>(count));
  std::vector<TrajectorySet> sets(static_cast<std::size_t>(count));
  std::vector<double> open_loop_floor(static_cast<std::size_t>(count), 0.0);
  std::atomic<int> done{0};
  const int threads = options.threads > 0
                          ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ParallelFor(count, threads, [&](int i) {
    const double d = options.displacements_t[static_cast<std::size_t>(i)];
    Scenario run = scenario;
    run.displacement_t = d;
    run.name = scenario.name + "@" + std::to_string(static_cast<long>(d)) + "t";
    const Eigen::Index log_every =
        std::max<Eigen::Index>(1, std::lround(scenario.log_period_s / ship.periods.sensor_period_s));
    // The truth, logged at the sensor period: its governor output and measured pitch drive
    // the open-loop replays.
    Scenario fine = run;
    fine.log_period_s = ship.periods.sensor_period_s;
    SimulationOptions sim;
    sim.seed = options.seed;
    const std::unique_ptr<Ship> truth_ship = BuildVariantShip(variants[0], sources, d);
    const SimulationReport truth = Simulate(*truth_ship, ship, fine, sim);
    const train::Table truth_traj = FromSimulationLog(truth.log, log_every);
    const RecordedInputs inputs = RecordedInputsFromLog(truth.log, run.name);
    PlantState x0;
    x0 << truth.log.Column("state_pitch_ratio")(0), truth.log.Column("state_shaft_speed_rps")(0),
        truth.log.Column("state_engine_torque_nm")(0), truth.log.Column("state_ship_speed_mps")(0);
    OpenLoopOptions open;
    open.step_s = run.step_s;
    open.log_period_s = run.log_period_s;
    open.duration_s = run.duration_s;
    TrajectorySet& set = sets[static_cast<std::size_t>(i)];
    set.displacement_t = d;
    set.names.push_back("truth");
    set.tables.push_back(truth_traj);
    // The open-loop floor: the truth replayed from its own recorded inputs (what measurement
    // noise in the pitch and the held fuel index alone cost).
    open_loop_floor[static_cast<std::size_t>(i)] =
        Compare(FromOpenLoop(ReplayOpenLoop(truth_ship->plant, inputs, x0, open)), truth_traj,
                60.0)
            .speed_rmse_mps;
    for (std::size_t v = 1; v < variants.size(); ++v) {
      const std::unique_ptr<Ship> model = BuildVariantShip(variants[v], sources, d);
      const SimulationReport closed = Simulate(*model, ship, run, sim);
      const train::Table closed_traj = FromSimulationLog(closed.log, 1);
      const train::Table replay = ReplayOpenLoop(model->plant, inputs, x0, open);
      const train::Table open_traj = FromOpenLoop(replay);
      TrajectoryRow c = Compare(closed_traj, truth_traj, 60.0);
      c.loop = "closed";
      c.extrapolated_samples = closed.extrapolated_propeller_samples;
      TrajectoryRow o = Compare(open_traj, truth_traj, 60.0);
      o.loop = "open";
      o.extrapolated_samples = static_cast<int>(replay.Column("propeller_extrapolated").sum());
      for (TrajectoryRow* row : {&c, &o}) {
        row->displacement_t = d;
        row->model = variants[v].name;
        rows[static_cast<std::size_t>(i)].push_back(*row);
      }
      set.names.push_back(variants[v].name + "/closed");
      set.tables.push_back(closed_traj);
      set.names.push_back(variants[v].name + "/open");
      set.tables.push_back(open_traj);
    }
    say("simulations", std::to_string(static_cast<long>(d)) + " t (" + std::to_string(++done) +
                           "/" + std::to_string(count) + ")");
  });
  for (int i = 0; i < count; ++i) {
    for (const TrajectoryRow& row : rows[static_cast<std::size_t>(i)]) result.trajectories.push_back(row);
    const double d = options.displacements_t[static_cast<std::size_t>(i)];
    if (d == options.figure_ballast_t || d == options.figure_full_load_t) {
      result.trajectory_logs.push_back(std::move(sets[static_cast<std::size_t>(i)]));
    }
  }
  double floor_max = 0.0;
  for (double f : open_loop_floor) floor_max = std::max(floor_max, f);
  result.notes.push_back("open-loop floor: the true ship replayed from its own recorded inputs "
                         "(measured pitch, held fuel index) departs from its closed-loop run by "
                         "at most " + std::to_string(floor_max) + " m/s RMSE");
  end_stage("simulations");
  return result;
}

}  // namespace propsense::plant
