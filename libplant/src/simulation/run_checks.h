#pragma once
// Checks of one simulation run made before its first step, so that inputs the physics cannot
// take are reported by the file and key that hold them, with the allowed range, instead of
// surfacing deep inside the physics (e.g. a hull-table range error at some step):
//   - the scenario's external force within plus or minus the hull resistance at the top of the
//     hull table (a larger force alone would drive the ship beyond the table);
//   - the fixed RK4 step stable for the plant linearised at the run's initial steady state.
// And the context added to an error that still surfaces during the run (both files, the keys
// that bound it).
#include <string>

#include "propsense/plant/propulsion/propulsion_plant.h"
#include "propsense/plant/simulation/scenario.h"
#include "propsense/plant/simulation/ship_config.h"

namespace propsense::plant {

// Throws InputError "<scenario file>: external_force_n...: ... outside the allowed range ..."
// naming the ship file's hull.table_max_speed_mps that sets the range.
void CheckExternalForce(const Ship& ship, const ShipConfig& config, const Scenario& scenario);

// Throws InputError naming the scenario's step_s and the ship file key of the state whose mode
// RK4 would amplify (|R(lambda h)| > 1 for a decaying mode lambda of the Jacobian at x0).
void CheckStepStability(const PropulsionPlant& plant, const ShipConfig& config,
                        const Scenario& scenario, const PlantState& x0, const PlantInput& input0);

// The message of an error raised by the physics during a run, with the files and keys that
// bound the run: "<scenario> with <ship>, during the run: <what>; <keys>".
std::string RunErrorContext(const ShipConfig& config, const Scenario& scenario,
                            const std::string& what);

}  // namespace propsense::plant
