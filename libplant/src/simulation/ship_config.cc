#include "propsense/plant/simulation/ship_config.h"

#include <cmath>
#include <filesystem>

#include "internal/json_reader.h"
#include "internal/param_check.h"
#include "propsense/plant/hydrodynamics/holtrop_mennen.h"
#include "propsense/plant/hydrodynamics/hull_speed_table.h"
#include "propsense/plant/units.h"
#include "propsense/train/atomic_file.h"
#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

using internal::JsonObject;

// Runs a parameter struct's IsValid and reports its message under the section's key path.
template <class Params>
void Validate(const Params& params, const JsonObject& section) {
  std::string error;
  if (!params.IsValid(&error)) {
    const auto colon = error.find(':');
    section.Fail(error.substr(0, colon), colon == std::string::npos ? "invalid"
                                                                      : error.substr(colon + 2));
  }
}

void RequirePositive(const JsonObject& o, const std::string& key, double v) {
  if (!(v > 0.0)) o.Fail(key, "must be > 0");
}

HullParticulars ReadHull(JsonObject& o, ShipConfig* config) {
  HullParticulars h;
  h.length_waterline_m = o.Number("length_waterline_m");
  h.beam_m = o.Number("beam_m");
  h.appendage_area_m2 = o.Number("appendage_area_m2");
  h.appendage_form_factor = o.Number("appendage_form_factor");
  h.stern_shape_coefficient = o.Number("stern_shape_coefficient");
  h.water_density_kgpm3 = o.Number("water_density_kgpm3");
  h.kinematic_viscosity_m2ps = o.Number("kinematic_viscosity_m2ps");
  o.OptionalPlainString("conditions_derivation");
  for (JsonObject& c : o.ObjectArray("conditions")) {
    LoadingCondition lc;
    lc.displacement_t = c.Number("displacement_t");
    lc.draught_fore_m = c.Number("draught_fore_m");
    lc.draught_aft_m = c.Number("draught_aft_m");
    lc.length_waterline_m = c.Number("length_waterline_m");
    lc.block_coefficient = c.Number("block_coefficient");
    lc.midship_coefficient = c.Number("midship_coefficient");
    lc.waterplane_coefficient = c.Number("waterplane_coefficient");
    lc.lcb_percent = c.Number("lcb_percent");
    lc.transom_area_m2 = c.Number("transom_area_m2");
    lc.bulb_area_m2 = c.Number("bulb_area_m2");
    lc.bulb_centre_height_m = c.Number("bulb_centre_height_m");
    if (c.Has("wetted_surface_m2")) lc.wetted_surface_m2 = c.Number("wetted_surface_m2");
    c.Finish();
    h.conditions.push_back(lc);
  }
  config->ship_motion.added_mass_coefficient = o.Number("added_mass_coefficient");
  config->hull_table_max_speed_mps = o.Number("table_max_speed_mps");
  RequirePositive(o, "table_max_speed_mps", config->hull_table_max_speed_mps);

  const std::string resistance = o.String("resistance_model");
  if (resistance == "holtrop_mennen") {
    config->resistance_kind = ResistanceModelKind::kHoltropMennen;
  } else if (resistance == "conventional") {
    config->resistance_kind = ResistanceModelKind::kConventional;
    JsonObject law = o.Object("conventional_resistance");
    config->conventional_resistance.coefficients = law.NumberArray("coefficients");
    config->conventional_resistance.fitted_displacement_t = law.Number("fitted_displacement_t");
    config->conventional_resistance.max_speed_mps = law.Number("max_speed_mps");
    law.Finish();
    Validate(config->conventional_resistance, law);
  } else {
    o.Fail("resistance_model", "expected \"holtrop_mennen\" or \"conventional\"");
  }
  const std::string factors = o.String("propulsion_factors");
  if (factors == "holtrop_mennen") {
    config->factors_kind = PropulsionFactorsKind::kHoltropMennen;
  } else if (factors == "fixed") {
    config->factors_kind = PropulsionFactorsKind::kFixed;
    config->fixed_wake_fraction = o.Number("wake_fraction");
    config->fixed_thrust_deduction = o.Number("thrust_deduction");
    if (config->fixed_wake_fraction < 0.0 || config->fixed_wake_fraction >= 1.0) {
      o.Fail("wake_fraction", "must be in [0, 1)");
    }
    if (config->fixed_thrust_deduction < 0.0 || config->fixed_thrust_deduction >= 1.0) {
      o.Fail("thrust_deduction", "must be in [0, 1)");
    }
  } else {
    o.Fail("propulsion_factors", "expected \"holtrop_mennen\" or \"fixed\"");
  }
  o.Finish();
  return h;
}

void ReadPropeller(JsonObject& o, ShipConfig* config) {
  const std::string model = o.String("model");
  const double diameter = o.Number("diameter_m");
  const int count = o.Integer("count");
  if (count < 1 || count > 4) o.Fail("count", "must be in [1, 4]");
  config->ship_motion.propeller_count = count;
  config->hull.propeller_count = count;
  config->hull.propeller_diameter_m = diameter;
  config->hull.propeller_shaft_height_m = o.Number("shaft_centre_height_m");
  config->min_tip_immersion_m = o.Number("min_tip_immersion_m");
  if (!(config->hull.propeller_shaft_height_m > 0.0)) o.Fail("shaft_centre_height_m", "must be > 0");
  if (!(config->min_tip_immersion_m >= 0.0)) o.Fail("min_tip_immersion_m", "must be >= 0");
  if (model == "b_series") {
    config->propeller_kind = PropellerModelKind::kBSeries;
    config->b_series.diameter_m = diameter;
    config->b_series.expanded_area_ratio = o.Number("expanded_area_ratio");
    config->b_series.blade_count = o.Integer("blade_count");
    config->b_series.water_density_kgpm3 = config->hull.water_density_kgpm3;
    Validate(config->b_series, o);
    if (o.Has("scale_correction")) {
      JsonObject sc = o.Object("scale_correction");
      Ittc78ScaleCorrectionInput in;
      in.chord_m = sc.Number("chord_075r_m");
      in.thickness_chord_ratio = sc.Number("thickness_chord_ratio_075r");
      in.blade_roughness_m = sc.Number("blade_roughness_m");
      in.model_reynolds_number = sc.Number("model_reynolds_number");
      sc.Finish();
      Validate(in, sc);
      config->scale_correction = in;
    }
    if (o.Has("relative_rotative_efficiency_pitch_ratio")) {
      config->relative_rotative_efficiency_pitch_ratio =
          o.Number("relative_rotative_efficiency_pitch_ratio");
      if (!(config->relative_rotative_efficiency_pitch_ratio >= 0.0 &&
            config->relative_rotative_efficiency_pitch_ratio <= 2.0)) {
        o.Fail("relative_rotative_efficiency_pitch_ratio", "must be in [0, 2] (0 = eta_R not applied)");
      }
    }
  } else if (model == "bilinear") {
    config->propeller_kind = PropellerModelKind::kBilinear;
    BilinearCoefficients& b = config->bilinear;
    b.diameter_m = diameter;
    b.thrust_nn = o.NumberArray("thrust_nn");
    b.thrust_nva = o.NumberArray("thrust_nva");
    b.torque_nn = o.NumberArray("torque_nn");
    b.torque_nva = o.NumberArray("torque_nva");
    b.min_pitch_ratio = o.Number("min_pitch_ratio");
    b.max_pitch_ratio = o.Number("max_pitch_ratio");
    b.water_density_kgpm3 = config->hull.water_density_kgpm3;
    Validate(b, o);
  } else {
    o.Fail("model", "expected \"b_series\" or \"bilinear\"");
  }
  o.Finish();
}

void ReadEngine(JsonObject& o, DieselEngineParameters* e) {
  e->rated_power_w = 1000.0 * o.Number("rated_power_kw");
  RequirePositive(o, "rated_power_kw", e->rated_power_w);
  e->rated_speed_rps = RpmToRps(o.Number("rated_speed_rpm"));
  RequirePositive(o, "rated_speed_rpm", e->rated_speed_rps);
  e->max_fuel_torque_fraction = o.Number("max_fuel_torque_fraction");
  e->torque_time_constant_s = o.Number("torque_time_constant_s");
  JsonObject limit = o.Object("torque_limit");
  e->torque_limit.x = limit.NumberArray("speed_fraction");
  e->torque_limit.y = limit.NumberArray("torque_fraction");
  limit.Finish();
  std::string error;
  if (!e->torque_limit.IsValid(&error)) o.Fail("torque_limit", error);
  e->bore_m = o.Number("bore_m");
  e->stroke_m = o.Number("stroke_m");
  e->cylinder_count = o.Integer("cylinder_count");
  e->strokes_per_cycle = o.Integer("strokes_per_cycle");
  // g/kWh -> kg/J: 1 g/kWh = 1e-3 kg / 3.6e6 J.
  e->sfoc_baseline_kg_per_j = o.Number("sfoc_baseline_g_per_kwh") * 1e-3 / 3.6e6;
  RequirePositive(o, "sfoc_baseline_g_per_kwh", e->sfoc_baseline_kg_per_j);
  e->friction_mep_pa = o.Number("friction_mep_pa");
  e->friction_mep_pa_per_mps = o.Number("friction_mep_pa_per_mps");
  o.Finish();
  Validate(*e, o);
}

CombinatorCurve ReadCurve(JsonObject o) {
  CombinatorCurve c;
  const std::vector<double> handle = o.NumberArray("handle");
  std::vector<double> rpm = o.NumberArray("shaft_speed_rpm");
  for (double& r : rpm) r = RpmToRps(r);
  c.shaft_speed_rps = {handle, rpm};
  c.pitch_ratio = {handle, o.NumberArray("pitch_ratio")};
  o.Finish();
  std::string error;
  if (!c.IsValid(&error)) {
    const auto colon = error.find(':');
    o.Fail(error.substr(0, colon), error.substr(colon + 2));
  }
  return c;
}

}  // namespace

bool ControlPeriods::IsValid(std::string* error) const {
  internal::ParamCheck c(error);
  c.Positive("sensor_period_s", sensor_period_s);
  c.Positive("pitch_controller_period_s", pitch_controller_period_s);
  c.Positive("governor_period_s", governor_period_s);
  c.Positive("upper_level_period_s", upper_level_period_s);
  return c.ok();
}

ShipConfig ParseShipConfig(std::string_view json_text, const std::string& source_name) {
  const nlohmann::json json = internal::ParseJsonText(std::string(json_text), source_name);
  JsonObject top(json, "", source_name, /*sourced=*/true);
  ShipConfig config;
  config.source_file = source_name;
  config.name = top.PlainString("name");
  top.OptionalPlainString("description");
  top.OptionalPlainString("derivation");

  JsonObject hull = top.Object("hull");
  config.hull = ReadHull(hull, &config);
  JsonObject propeller = top.Object("propeller");
  ReadPropeller(propeller, &config);
  {
    std::string error;
    if (!config.hull.IsValid(&error)) {
      const auto colon = error.find(':');
      hull.Fail(error.substr(0, colon),
                colon == std::string::npos ? error : error.substr(colon + 2));
    }
  }
  config.ship_motion.length_waterline_m = config.hull.length_waterline_m;
  config.ship_motion.water_density_kgpm3 = config.hull.water_density_kgpm3;
  Validate(config.ship_motion, hull);

  JsonObject pitch = top.Object("pitch_actuator");
  PitchActuatorParameters& pa = config.pitch_actuator;
  pa.gain_per_s = pitch.Number("gain_per_s");
  pa.min_rate_per_s = pitch.Number("min_rate_per_s");
  pa.max_rate_per_s = pitch.Number("max_rate_per_s");
  pa.min_pitch_ratio = pitch.Number("min_pitch_ratio");
  pa.max_pitch_ratio = pitch.Number("max_pitch_ratio");
  pitch.Finish();
  Validate(pa, pitch);

  JsonObject engine = top.Object("engine");
  ReadEngine(engine, &config.engine);

  JsonObject shaft = top.Object("shaft");
  ShaftParameters& sp = config.shaft;
  sp.inertia_kgm2 = shaft.Number("inertia_kgm2");
  sp.gear_ratio = shaft.Number("gear_ratio");
  sp.friction_static_nm = shaft.Number("friction_static_nm");
  sp.friction_viscous_nm_per_rps = shaft.Number("friction_viscous_nm_per_rps");
  sp.friction_smoothing_rps = shaft.Number("friction_smoothing_rps");
  shaft.Finish();
  Validate(sp, shaft);

  JsonObject governor = top.Object("governor");
  GovernorParameters& gp = config.governor;
  gp.proportional_gain_per_rps = governor.Number("proportional_gain_per_rps");
  gp.integral_time_s = governor.Number("integral_time_s");
  gp.anti_windup_gain_rps = governor.Number("anti_windup_gain_rps");
  gp.min_fuel_index = governor.Number("min_fuel_index");
  gp.max_fuel_index = governor.Number("max_fuel_index");
  gp.speed_filter_time_s = governor.Number("speed_filter_time_s");
  governor.Finish();
  Validate(gp, governor);

  JsonObject overload = top.Object("overload_control");
  OverloadControlParameters& op = config.overload_control;
  op.load_threshold = overload.Number("load_threshold");
  op.reduction_gain_per_s = overload.Number("reduction_gain_per_s");
  op.recovery_rate_per_s = overload.Number("recovery_rate_per_s");
  op.max_pitch_reduction = overload.Number("max_pitch_reduction");
  overload.Finish();
  Validate(op, overload);

  JsonObject combinator = top.Object("combinator");
  config.combinator.manoeuvring = ReadCurve(combinator.Object("manoeuvring"));
  config.combinator.economy = ReadCurve(combinator.Object("economy"));
  combinator.Finish();

  JsonObject speed = top.Object("ship_speed_controller");
  ShipSpeedControllerParameters& ssc = config.ship_speed_controller;
  ssc.proportional_gain_per_mps = speed.Number("proportional_gain_per_mps");
  ssc.integral_time_s = speed.Number("integral_time_s");
  ssc.max_handle_rate_per_s = speed.Number("max_handle_rate_per_s");
  ssc.speed_filter_time_s = speed.Number("speed_filter_time_s");
  speed.Finish();
  Validate(ssc, speed);

  JsonObject optimiser = top.Object("efficiency_optimiser");
  EfficiencyOptimiserOptions& eo = config.efficiency_optimiser;
  eo.min_shaft_speed_rps = RpmToRps(optimiser.Number("min_shaft_speed_rpm"));
  eo.max_shaft_speed_rps = RpmToRps(optimiser.Number("max_shaft_speed_rpm"));
  RequirePositive(optimiser, "min_shaft_speed_rpm", eo.min_shaft_speed_rps);
  if (!(eo.max_shaft_speed_rps > eo.min_shaft_speed_rps)) {
    optimiser.Fail("max_shaft_speed_rpm", "must be greater than min_shaft_speed_rpm");
  }
  eo.min_pitch_ratio = optimiser.Number("min_pitch_ratio");
  eo.max_pitch_ratio = optimiser.Number("max_pitch_ratio");
  eo.max_load_ratio = optimiser.Number("max_load_ratio");
  config.optimiser_speed_step_mps = optimiser.Number("speed_step_mps");
  RequirePositive(optimiser, "speed_step_mps", config.optimiser_speed_step_mps);
  optimiser.Finish();
  Validate(eo, optimiser);

  JsonObject periods = top.Object("control_periods");
  ControlPeriods& cp = config.periods;
  cp.sensor_period_s = periods.Number("sensor_period_s");
  cp.pitch_controller_period_s = periods.Number("pitch_controller_period_s");
  cp.governor_period_s = periods.Number("governor_period_s");
  cp.upper_level_period_s = periods.Number("upper_level_period_s");
  periods.Finish();
  Validate(cp, periods);

  JsonObject sensors = top.Object("sensors");
  for (int i = 0; i < kSensorCount; ++i) {
    const char* name = ToString(static_cast<SensorId>(i));
    JsonObject s = sensors.Object(name);
    config.sensors.noise_std[i] = s.Number("noise_std");
    if (config.sensors.noise_std[i] < 0.0) s.Fail("noise_std", "must be >= 0");
    s.Finish();
  }
  sensors.Finish();
  top.Finish();
  return config;
}

ShipConfig LoadShipConfig(const std::string& path) {
  const std::string text = ReadFileToString(path);
  return ParseShipConfig(text, std::filesystem::path(path).filename().string());
}

PiecewiseLinear RelativeRotativeEfficiencyTable(const ShipConfig& config) {
  PiecewiseLinear table;
  if (!config.apply_relative_rotative_efficiency ||
      !(config.relative_rotative_efficiency_pitch_ratio > 0.0) ||
      config.factors_kind != PropulsionFactorsKind::kHoltropMennen ||
      config.hull.conditions.empty()) {
    return table;
  }
  const HullParticulars& hull = config.hull;
  const double lo = hull.min_displacement_t(), hi = hull.max_displacement_t();
  const int nodes = hi > lo ? 15 : 1;
  for (int k = 0; k < nodes; ++k) {
    const double delta = nodes == 1 ? lo : lo + (hi - lo) * k / (nodes - 1);
    HoltropMennenInput input = MakeHoltropMennenInput(hull, hull.AtDisplacement(delta));
    input.pitch_ratio = config.relative_rotative_efficiency_pitch_ratio;
    input.expanded_area_ratio = config.b_series.expanded_area_ratio;
    // eta_R does not depend on speed in HM 1982 (twin- and single-screw formulas); any speed.
    const HoltropMennenResult r = ComputeHoltropMennen(input, 5.0, HoltropMennenOptions{});
    if (!r.relative_rotative_efficiency) return PiecewiseLinear{};
    table.x.push_back(delta);
    table.y.push_back(*r.relative_rotative_efficiency);
  }
  return table;
}

std::unique_ptr<Ship> BuildShip(const ShipConfig& config,
                                std::optional<double> run_displacement_t) {
  return BuildShip(config, run_displacement_t, ComponentOverrides{});
}

std::unique_ptr<Ship> BuildShip(const ShipConfig& config, std::optional<double> run_displacement_t,
                                const ComponentOverrides& overrides) {
  std::shared_ptr<const PropellerModel> propeller = overrides.propeller;
  std::shared_ptr<const PropellerModel> model_propeller = overrides.propeller;
  if (!propeller && config.propeller_kind == PropellerModelKind::kBSeries) {
    model_propeller = std::make_shared<BSeriesPropeller>(config.b_series);
    propeller = model_propeller;
    if (config.scale_correction && config.apply_scale_correction) {
      propeller = std::make_shared<BSeriesPropeller>(
          config.b_series, ComputeIttc78ScaleCorrection(*config.scale_correction,
                                                        config.b_series.diameter_m,
                                                        config.b_series.blade_count));
    }
  } else if (!propeller) {
    propeller = std::make_shared<BilinearPropeller>(config.bilinear);
    model_propeller = propeller;
  }
  HoltropMennenTableOptions table;
  table.max_speed_mps = config.hull_table_max_speed_mps;
  std::shared_ptr<const ResistanceModel> resistance = overrides.resistance;
  std::shared_ptr<const PropulsionFactors> factors = overrides.propulsion_factors;
  const bool hm_resistance =
      !resistance && config.resistance_kind == ResistanceModelKind::kHoltropMennen;
  const bool hm_factors =
      !factors && config.factors_kind == PropulsionFactorsKind::kHoltropMennen;
  if (hm_resistance && hm_factors) {
    // One Holtrop-Mennen evaluation per table node for R, w and t (the same tables as built
    // separately): most of the cost of building a ship.
    const HoltropMennenTabulation tabulation = TabulateHoltropMennen(config.hull, table);
    resistance = std::make_shared<HoltropMennenResistance>(tabulation);
    factors = std::make_shared<HoltropMennenPropulsionFactors>(tabulation);
  } else if (hm_resistance) {
    resistance = std::make_shared<HoltropMennenResistance>(config.hull, table);
  } else if (hm_factors) {
    factors = std::make_shared<HoltropMennenPropulsionFactors>(config.hull, table);
  }
  if (!resistance) {
    resistance = std::make_shared<ConventionalResistance>(config.conventional_resistance);
  }
  if (!factors) {
    factors = std::make_shared<FixedPropulsionFactors>(config.fixed_wake_fraction,
                                                       config.fixed_thrust_deduction);
  }
  if (run_displacement_t.has_value()) {
    auto speed_table = std::make_shared<HullSpeedTable>(resistance, factors, *run_displacement_t,
                                                  config.hull_table_max_speed_mps,
                                                  kHullSpeedTableStep_mps);
    resistance = speed_table;
    factors = speed_table;
  }
  PropulsionPlant plant(PitchActuator(config.pitch_actuator), DieselEngine(config.engine),
                        Shaft(config.shaft),
                        ShipMotion(config.ship_motion, resistance, factors, run_displacement_t),
                        propeller);
  if (!overrides.propeller && !overrides.propulsion_factors) {
    plant.set_relative_rotative_efficiency(RelativeRotativeEfficiencyTable(config));
  }
  return std::unique_ptr<Ship>(new Ship{propeller, model_propeller, resistance, factors, std::move(plant),
                                        Governor(config.governor),
                                        OverloadControl(config.overload_control),
                                        Combinator(config.combinator),
                                        ShipSpeedController(config.ship_speed_controller)});
}

}  // namespace propsense::plant
