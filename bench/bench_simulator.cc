// Simulated seconds per second for the ferry at the default step (0.05 s), without the log:
//  1. every shipped scenario (datasets/scenarios/*.json, each on datasets/ships/ferry.json, the
//     only ship file and the one the dataset generator uses), over the scenario's own duration:
//     the integration loop alone and the whole Simulate call (building the ship and its hull
//     tables, the efficiency optimiser's table, the trim, the loop), in thread CPU time, best
//     of N; the slowest whole call is the headline (issue 14: >= 100 000x real time);
//  2. fault_diesel_gain stretched to one hour of ship time (the long-run loop rate);
//  3. a per-component timing of one plant right-hand side to say where the loop's time goes.
//   build/bench/bench_simulator [ROOT] [REPEATS] [ONLY]
// ROOT defaults to the source dir, REPEATS to 7; ONLY (part of a scenario name) times only the
// matching scenarios and skips parts 2 and 3 (for a profiler run on one scenario).
#include <time.h>

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "propsense/plant/simulation/scenario.h"
#include "propsense/plant/simulation/simulator.h"

namespace {

using Clock = std::chrono::steady_clock;
volatile double g_sink = 0.0;

template <class F>
double NanosecondsPerCall(F&& f, int calls) {
  const auto start = Clock::now();
  double acc = 0.0;
  for (int i = 0; i < calls; ++i) acc += f(i);
  g_sink = acc;
  return std::chrono::duration<double, std::nano>(Clock::now() - start).count() / calls;
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct ScenarioTiming {
  std::string name;
  std::string mode;
  double simulated_s = 0.0;
  double best_call_cpu_s = 1e300;   // whole Simulate call, thread CPU
  double best_loop_factor = 0.0;    // the loop alone, simulated s per CPU s
};

// Best of `repeats` runs of one scenario over its own duration, log off.
ScenarioTiming TimeScenario(const propsense::plant::ShipConfig& ship,
                            const propsense::plant::Scenario& scenario, int repeats) {
  using namespace propsense::plant;
  SimulationOptions options;
  options.record_log = false;
  ScenarioTiming timing;
  timing.name = scenario.name;
  timing.mode = ToString(scenario.mode);
  for (int repeat = 0; repeat < repeats; ++repeat) {
    const double cpu0 = ThreadCpuSeconds();
    const SimulationReport r = Simulate(ship, scenario, options);
    timing.best_call_cpu_s = std::min(timing.best_call_cpu_s, ThreadCpuSeconds() - cpu0);
    timing.best_loop_factor = std::max(timing.best_loop_factor, r.cpu_realtime_factor);
    timing.simulated_s = r.simulated_s;
  }
  return timing;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace propsense::plant;
  const std::string root = argc > 1 ? argv[1] : PROPSENSE_SOURCE_DIR;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 7;
  const std::string only = argc > 3 ? argv[3] : "";
  const ShipConfig ship = LoadShipConfig(root + "/datasets/ships/ferry.json");

  std::vector<std::string> scenario_files;
  for (const auto& entry : std::filesystem::directory_iterator(root + "/datasets/scenarios")) {
    if (entry.path().extension() == ".json" &&
        entry.path().stem().string().find(only) != std::string::npos) {
      scenario_files.push_back(entry.path().string());
    }
  }
  std::sort(scenario_files.begin(), scenario_files.end());
  // Two lengths per scenario: its own duration (what the shipped file costs; the set-up is a
  // large share of a 600-900 s run) and one hour of ship time (the figure: the set-up
  // amortised as in a long voyage; the events all lie in the first 500 s).
  std::printf("every shipped scenario on ferry.json, log off, thread CPU time, best of %d "
              "(x real = ship seconds per CPU second):\n"
              "  %-34s %-12s %7s %12s %12s %10s %12s %10s\n",
              repeats, "scenario", "mode", "ship s", "loop x real", "call x real", "call ms",
              "1 h x real", "1 h ms");
  std::string slowest_own, slowest_hour;
  double slowest_own_factor = 1e300, slowest_hour_factor = 1e300;
  for (const std::string& file : scenario_files) {
    const Scenario own = LoadScenario(file);
    Scenario hour = own;
    hour.duration_s = 3600.0;
    const ScenarioTiming t = TimeScenario(ship, own, repeats);
    const ScenarioTiming t_hour = TimeScenario(ship, hour, repeats);
    const double own_factor = t.simulated_s / t.best_call_cpu_s;
    const double hour_factor = t_hour.simulated_s / t_hour.best_call_cpu_s;
    std::printf("  %-34s %-12s %7.0f %12.0f %12.0f %10.2f %12.0f %10.2f\n", t.name.c_str(),
                t.mode.c_str(), t.simulated_s, t.best_loop_factor, own_factor,
                t.best_call_cpu_s * 1e3, hour_factor, t_hour.best_call_cpu_s * 1e3);
    if (own_factor < slowest_own_factor) {
      slowest_own_factor = own_factor;
      slowest_own = t.name;
    }
    if (hour_factor < slowest_hour_factor) {
      slowest_hour_factor = hour_factor;
      slowest_hour = t.name;
    }
  }
  std::printf("slowest whole Simulate call: over 1 h of ship time %s at %.0fx real time (target "
              ">= 100000x); over its own duration %s at %.0fx\n\n",
              slowest_hour.c_str(), slowest_hour_factor, slowest_own.c_str(),
              slowest_own_factor);
  if (!only.empty()) return 0;

  Scenario scenario = LoadScenario(root + "/datasets/scenarios/fault_diesel_gain.json");
  scenario.duration_s = 3600.0;  // one hour of ship time
  SimulationOptions options;
  options.record_log = false;
  // The report's realtime_factor uses wall time of the integration loop; on a shared machine
  // the thread's CPU time of the whole Simulate call (including building the ship, the hull
  // table and the trim) is printed as well.
  double best = 0.0, best_wall = 1e9, best_cpu = 1e9, best_loop_cpu = 0.0;
  for (int repeat = 0; repeat < repeats; ++repeat) {
    timespec cpu0{}, cpu1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
    const SimulationReport r = Simulate(ship, scenario, options);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
    const double cpu_s = static_cast<double>(cpu1.tv_sec - cpu0.tv_sec) +
                         1e-9 * static_cast<double>(cpu1.tv_nsec - cpu0.tv_nsec);
    best_cpu = std::min(best_cpu, cpu_s);
    best_loop_cpu = std::max(best_loop_cpu, r.cpu_realtime_factor);
    if (r.realtime_factor > best) {
      best = r.realtime_factor;
      best_wall = r.wall_s;
    }
  }
  std::printf("simulator: ferry, %s, 3600 s at step %.3f s: best of %d = %.0fx real time "
              "(%.2f ms wall per simulated hour in the loop; target >= 100000x, < 36 ms); "
              "per CPU second of the loop %.0fx; whole Simulate call %.2f ms thread CPU time\n",
              scenario.name.c_str(), scenario.step_s, repeats, best, best_wall * 1e3, best_loop_cpu,
              best_cpu * 1e3);

  // Where the time goes: one call of each part of the right-hand side, built as Simulate
  // builds it (per-run hull speed table and surge inertia at the run's displacement).
  const std::unique_ptr<Ship> built = BuildShip(ship, scenario.displacement_t);
  const PropulsionPlant& plant = built->plant;
  const int calls = 2000000;
  const double delta = scenario.displacement_t;
  auto jitter = [](int i) { return 1e-6 * (i & 1023); };
  PlantState x;
  x << 1.0, 2.0, 100e3, 9.0;
  PlantInput input;
  input.displacement_t = delta;
  input.fuel_index = 0.7;
  const PlantFaultValues faults;
  PlantState dxdt;
  const double t_rhs = NanosecondsPerCall(
      [&](int i) {
        x[3] = 9.0 + jitter(i);
        plant.Derivative(x, input, faults, 0.0, &dxdt);
        return dxdt[3];
      },
      calls);
  const double t_prop = NanosecondsPerCall(
      [&](int i) { return plant.propeller().Evaluate(2.0, 7.8 + jitter(i), 1.0).thrust_n; }, calls);
  const double t_hull = NanosecondsPerCall(
      [&](int i) { return plant.ship().Terms(9.0 + jitter(i), delta).resistance_n; }, calls);
  const std::unique_ptr<Ship> direct = BuildShip(ship);  // Holtrop-Mennen tables, no run table
  const double t_hm = NanosecondsPerCall(
      [&](int i) {
        return direct->resistance->Resistance(9.0 + jitter(i), delta) +
               direct->propulsion_factors->WakeFraction(9.0 + jitter(i), delta) +
               direct->propulsion_factors->ThrustDeduction(9.0 + jitter(i), delta);
      },
      calls);
  const double t_mass = NanosecondsPerCall(
      [&](int i) { return plant.ship().SurgeInertia(delta) + jitter(i); }, calls);
  const double t_engine = NanosecondsPerCall(
      [&](int i) { return plant.engine().TorqueRate(1e5, 0.7 + jitter(i), 0.0); }, calls);
  const double t_shaft = NanosecondsPerCall(
      [&](int i) { return plant.shaft().Acceleration(2.0 + jitter(i), 1e5, 4e5); }, calls);
  const FaultSchedule schedule(scenario.faults);
  const double t_faults = NanosecondsPerCall(
      [&](int i) { return schedule.PlantFaults(300.0 + jitter(i)).diesel_gain_change; }, calls);
  const double t_profile = NanosecondsPerCall(
      [&](int i) { return scenario.external_force_n.Evaluate(300.0 + jitter(i)); }, calls);
  std::printf("per call [ns]: plant Derivative %.1f = propeller %.1f + hull R, w, t (run table) "
              "%.1f + surge inertia %.1f + engine %.1f + shaft %.1f; per stage also faults %.1f + "
              "T_ext profile %.1f. (R, w, t from the Holtrop-Mennen tables directly: %.1f)\n",
              t_rhs, t_prop, t_hull, t_mass, t_engine, t_shaft, t_faults, t_profile, t_hm);
  std::printf("RK4 step = 4 stages: about %.0f ns of right-hand side per step, %.0f steps per "
              "simulated second\n",
              4.0 * (t_rhs + t_faults + t_profile), 1.0 / scenario.step_s);
  return 0;
}
