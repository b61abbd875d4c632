// Hostile ship and scenario files whose values the physics cannot take: the error names the file
// and key that caused it and the allowed range, before the first step where the range is known
// (run_checks.h), and with both files and the bounding keys when it surfaces during the run.
#include "simulation/run_checks.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "propsense/plant/simulation/simulator.h"
#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

const std::string kSource = PROPSENSE_SOURCE_DIR;

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The shipped ferry with one sourced value replaced, parsed as the file "hostile_ship.json".
ShipConfig HostileShip(const std::string& section, const std::string& key, double value) {
  nlohmann::json ship = ReadJson(kSource + "/datasets/ships/ferry.json");
  nlohmann::json& entry = ship[section][key];
  if (entry.is_object()) {
    entry["value"] = value;
  } else {
    entry = value;
  }
  return ParseShipConfig(ship.dump(), "hostile_ship.json");
}

Scenario ShortScenario(const std::function<void(nlohmann::json*)>& edit = {}) {
  nlohmann::json s = ReadJson(kSource + "/datasets/scenarios/speed_step_full_load.json");
  s["duration_s"] = 120.0;
  if (edit) edit(&s);
  return ParseScenario(s.dump(), "hostile_scenario.json");
}

std::string InputErrorOf(const ShipConfig& ship, const Scenario& scenario) {
  SimulationOptions options;
  options.record_log = false;
  try {
    Simulate(ship, scenario, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Six significant digits, as the messages print numbers.
std::string Six(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void ExpectContains(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
}

// RK4's stability interval on the negative real axis ends at z = -2.785293563... (Hairer &
// Wanner, Solving ODEs II, sec. IV.2, Fig. 2.1): the engine torque lag is the linear mode
// -1/tau (seed eq. 8), so with tau = 0.01 s the longest stable step is 0.02785293563 s.
TEST(RunChecks, AStiffEngineLagInTheShipFileNamesTheKeyAndRk4sStepLimit) {
  const ShipConfig ship = HostileShip("engine", "torque_time_constant_s", 0.01);
  const std::string message = InputErrorOf(ship, ShortScenario());
  ExpectContains(message, "hostile_scenario.json: step_s: 0.05 s");
  ExpectContains(message, "hostile_ship.json engine.torque_time_constant_s");
  ExpectContains(message, "allowed step_s <= 0.0278529 s");
  // Inside the limit the same ship runs (0.025 s divides the ship's 0.1 s control periods).
  EXPECT_EQ(InputErrorOf(ship, ShortScenario([](nlohmann::json* s) { (*s)["step_s"] = 0.025; })), "");
}

TEST(RunChecks, ATinyShaftInertiaNamesTheShaftKeyBeforeAnyStep) {
  const std::string message =
      InputErrorOf(HostileShip("shaft", "inertia_kgm2", 100.0), ShortScenario());
  ExpectContains(message, "hostile_scenario.json: step_s");
  ExpectContains(message, "hostile_ship.json shaft.inertia_kgm2");
  ExpectContains(message, "shaft speed mode");
}

TEST(RunChecks, TheShippedShipAndScenarioPassBothChecks) {
  const ShipConfig ship = LoadShipConfig(kSource + "/datasets/ships/ferry.json");
  EXPECT_EQ(InputErrorOf(ship, ShortScenario()), "");
}

// The allowed external force is the hull resistance at the table's top speed at the run's
// displacement: beyond it the force alone drives the ship out of the table.
TEST(RunChecks, AnExternalForceBeyondTheHullTableIsRefusedByScenarioKeyWithTheRange) {
  const ShipConfig ship = LoadShipConfig(kSource + "/datasets/ships/ferry.json");
  const auto built = BuildShip(ship, 23500.0);
  const double limit = built->resistance->Resistance(ship.hull_table_max_speed_mps, 23500.0);
  const std::string message = InputErrorOf(ship, ShortScenario([](nlohmann::json* s) {
    (*s)["external_force_n"] = {{"initial", 0.0},
                                {"events", {{{"time_s", 30.0}, {"value", -1e12}}}}};
  }));
  ExpectContains(message, "hostile_scenario.json: external_force_n.events[0].value: -1e+12 N");
  ExpectContains(message, "allowed range [-" + Six(limit));
  ExpectContains(message, "ferry.json hull.table_max_speed_mps = 13 m/s");
  // Just inside the range the check passes (the run then decelerates astern within the table).
  const double inside = 0.5 * limit;
  EXPECT_EQ(InputErrorOf(ship, ShortScenario([inside](nlohmann::json* s) {
              (*s)["external_force_n"] = {{"initial", 0.0},
                                          {"events", {{{"time_s", 30.0}, {"value", -inside}}}}};
            })),
            "");
}

// A value with no load-time range that still drives the ship beyond the hull table during the
// run: the message names both files and the ship key that bounds the speed.
TEST(RunChecks, ASpeedBeyondTheHullTableDuringTheRunNamesBothFilesAndTheBoundingKey) {
  const std::string message =
      InputErrorOf(HostileShip("hull", "table_max_speed_mps", 3.0), ShortScenario());
  ExpectContains(message, "hostile_scenario.json with hostile_ship.json, during the run:");
  ExpectContains(message, "ship_speed_mps");
  ExpectContains(message, "hostile_ship.json hull.table_max_speed_mps (3 m/s)");
}

}  // namespace
}  // namespace propsense::plant
