#pragma once
// Holtrop & Mennen resistance and propulsion-factor method:
//   J. Holtrop, G. G. J. Mennen, "An approximate power prediction method", International
//   Shipbuilding Progress 29 (335), 1982 ("HM 1982");
//   J. Holtrop, "A statistical re-analysis of resistance and propulsion data", International
//   Shipbuilding Progress 31 (363), 1984 ("H 1984").
// Formulas as collected and checked in domain.md section 3 (each cited in holtrop_mennen.cc).
// The worked example of HM 1982 is the regression test (tests/plant/holtrop_mennen_test.cc).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "propsense/plant/hydrodynamics/hull.h"

namespace propsense::plant {

enum class HoltropMennenForm { k1982, k1984 };
const char* ToString(HoltropMennenForm form);
bool FromString(std::string_view text, HoltropMennenForm* form);

// Single-screw wake and thrust-deduction sets: H 1984 re-analysis, or the older set
// (attributed to HM 1982; FreeShip labels the sets "1984" and "1988", see domain.md 3.6).
enum class SingleScrewFactors { k1984, kOlder };
const char* ToString(SingleScrewFactors set);
bool FromString(std::string_view text, SingleScrewFactors* set);

// Defaults: the "1982/84" combination of domain.md 5.3 (1982 form factor, 1984 m4 wave form),
// which reproduces that table.
struct HoltropMennenOptions {
  HoltropMennenForm form_factor = HoltropMennenForm::k1982;  // 1+k1: HM 1982 or H 1984 form
  HoltropMennenForm wave_low_speed = HoltropMennenForm::k1984;  // m2 (1982) or m4 (1984)
  SingleScrewFactors single_screw_factors = SingleScrewFactors::k1984;
  double gravity_mps2 = 9.81;  // g as used in HM 1982
  // R_A = 1/2 rho V^2 S C_A is documented with the bare-hull S. The published HM 1982 example's
  // R_A (221.98 kN) is reproduced only with S + S_APP (see holtrop_mennen_test.cc); true
  // selects that reading.
  bool correlation_area_includes_appendages = false;
  bool IsValid(std::string* error) const;
};

// One loading condition of one ship, everything the method needs. Optional values are
// computed by the method's regressions when absent.
struct HoltropMennenInput {
  double length_waterline_m = 0.0;      // L (on the waterline)
  double beam_m = 0.0;                  // B
  double draught_fore_m = 0.0;          // T_F
  double draught_aft_m = 0.0;           // T_A
  double displaced_volume_m3 = 0.0;     // displacement volume (moulded)
  double lcb_percent = 0.0;             // lcb, % of L forward of 1/2 L
  double midship_coefficient = 0.0;     // C_M
  double waterplane_coefficient = 0.0;  // C_WP
  double bulb_area_m2 = 0.0;            // A_BT (0 = no bulb)
  double bulb_centre_height_m = 0.0;    // h_B
  double transom_area_m2 = 0.0;         // immersed A_T (0 = none)
  double appendage_area_m2 = 0.0;       // S_APP (0 = none)
  double appendage_form_factor = 0.0;   // (1+k2)_eq (needed when S_APP > 0)
  double stern_shape_coefficient = 0.0; // C_stern: -25 pram/gondola, -10 V, 0 normal, +10 U
  double propeller_diameter_m = 0.0;    // D
  int propeller_count = 0;              // 1 or 2
  double water_density_kgpm3 = 0.0;     // rho
  double kinematic_viscosity_m2ps = 0.0;  // nu
  std::optional<double> wetted_surface_m2;        // S; HM 1982 regression when absent
  std::optional<double> half_entrance_angle_deg;  // i_E; HM 1982 regression when absent
  std::optional<double> correlation_allowance;    // C_A; HM 1982 formula when absent
  std::optional<double> hull_roughness_m;         // k_s; adds the FreeShip term above 150 um
  std::optional<double> expanded_area_ratio;      // A_E/A_0, for single-screw eta_R
  std::optional<double> pitch_ratio;              // P/D, for twin-screw eta_R
  std::optional<double> bow_thruster_diameter_m;  // d of a bow-thruster tunnel opening
  std::optional<double> bow_thruster_opening_coefficient;  // C_BTO (0.003-0.012), with d
  bool IsValid(std::string* error) const;
};

struct HoltropMennenResult {
  // Geometry and intermediate coefficients (names as in HM 1982 / H 1984).
  double froude_number = 0.0, reynolds_number = 0.0;
  double block_coefficient = 0.0, prismatic_coefficient = 0.0;
  double wetted_surface_m2 = 0.0, length_of_run_m = 0.0, half_entrance_angle_deg = 0.0;
  double c1 = 0.0, c2 = 0.0, c3 = 0.0, c4 = 0.0, c5 = 0.0, c6 = 0.0, c7 = 0.0;
  double c12 = 0.0, c13 = 0.0, c14 = 0.0, c15 = 0.0, c16 = 0.0, c17 = 0.0;
  double m1 = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0, lambda = 0.0;
  double bulb_emergence = 0.0;          // P_B
  double bulb_froude_number = 0.0;      // Fn_i
  double transom_froude_number = 0.0;   // Fn_T
  // Resistance.
  double frictional_coefficient = 0.0;  // C_F (ITTC-57)
  double form_factor_1k1 = 0.0;         // 1+k1
  double correlation_allowance = 0.0;   // C_A (including any roughness term)
  double frictional_n = 0.0;            // R_F (without 1+k1)
  double appendage_n = 0.0;             // R_APP (including bow_thruster_n)
  double bow_thruster_n = 0.0;          // R_BTO of a bow-thruster opening (0 without one)
  double wave_n = 0.0;                  // R_W
  double bulb_n = 0.0;                  // R_B
  double transom_n = 0.0;               // R_TR
  double correlation_n = 0.0;           // R_A
  double total_n = 0.0;                 // R_T = R_F (1+k1) + R_APP + R_W + R_B + R_TR + R_A
  // Propulsion factors.
  double viscous_coefficient = 0.0;     // C_V = (1+k1) C_F + C_A
  double cp1 = 0.0, c8 = 0.0, c9 = 0.0, c10 = 0.0, c11 = 0.0, c19 = 0.0, c20 = 0.0;
  double wake_fraction = 0.0;           // w
  double thrust_deduction = 0.0;        // t
  std::optional<double> relative_rotative_efficiency;  // eta_R (needs A_E/A_0 or P/D)
};

// The full method at one speed (> 0; throws InputError on invalid input or speed <= 0).
HoltropMennenResult ComputeHoltropMennen(const HoltropMennenInput& input, double ship_speed_mps,
                                         const HoltropMennenOptions& options);

// Wetted surface of the bare hull, HM 1982 regression (used when S is not given).
double HoltropMennenWettedSurface(const HoltropMennenInput& input);
// Half angle of entrance i_E [deg], HM 1982 regression (used when i_E is not given).
double HoltropMennenHalfEntranceAngle(const HoltropMennenInput& input);
// ITTC-57 friction line C_F = 0.075 / (log10 Rn - 2)^2.
double IttcFrictionCoefficient(double reynolds_number);

// One loading condition of a hull as method input: its own T_F, T_A, L_WL and coefficients;
// S from the condition when given, else (and i_E always) from the regressions.
HoltropMennenInput MakeHoltropMennenInput(const HullParticulars& hull,
                                          const LoadingCondition& condition);

// ---- Range of validity ------------------------------------------------------------------------

enum class HoltropShipType { kTankerBulkCarrier, kTrawlerCoasterTug, kContainerShip, kCargoShip,
                             kRoRoFerry };
const char* ToString(HoltropShipType type);
bool FromString(std::string_view text, HoltropShipType* type);

// Ranges of the regression data per ship type, as quoted in the ydeos docstring (domain.md 3.7).
struct HoltropValidityRange {
  double max_froude_number;
  double min_prismatic, max_prismatic;  // C_P
  double min_length_beam, max_length_beam;  // L/B
  double min_beam_draught, max_beam_draught;  // B/T
};
HoltropValidityRange HoltropMennenValidityRange(HoltropShipType type);

struct ValidityIssue {
  std::string parameter;  // "Fn", "C_P", "L/B", "B/T" (prefixed by the condition, if any)
  double value = 0.0;
  double min = 0.0, max = 0.0;
  std::string ToString() const;  // e.g. "B/T = 5.38 outside [3.2, 4]"
};
// Which parameters are outside the range (empty = inside). Never throws for an out-of-range
// ship: the caller decides.
std::vector<ValidityIssue> CheckHoltropMennenValidity(const HoltropMennenInput& input,
                                                      double max_speed_mps,
                                                      HoltropShipType type);
// Per loading condition of the hull; parameters prefixed "conditions[i]."
std::vector<ValidityIssue> CheckHoltropMennenValidity(const HullParticulars& hull,
                                                      double max_speed_mps,
                                                      HoltropShipType type);

// ---- Fast models for the simulator ------------------------------------------------------------

struct HoltropMennenTableOptions {
  double max_speed_mps = 0.0;      // required: tabulated speed range [0, max_speed_mps]
  double speed_step_mps = 0.1;     // node spacing in speed
  int displacement_nodes = 33;     // nodes between min and max displacement (>= 2)
  HoltropMennenOptions method;
  bool IsValid(std::string* error) const;
};

// A function of (speed, displacement) tabulated on a grid: uniform speed nodes 0, h, ..., and
// uniform displacement nodes between min and max (one node if min == max). Evaluation: monotone
// cubic Hermite in speed (Fritsch & Carlson 1980 slopes, computed at construction), linear in
// displacement; no allocation. Arguments are clamped to the grid (callers check ranges).
class SpeedDisplacementTable {
 public:
  SpeedDisplacementTable() = default;
  // values[d * speed_nodes + i] at speed i*h, displacement node d.
  SpeedDisplacementTable(double speed_step_mps, int speed_nodes, double min_displacement_t,
                         double max_displacement_t, int displacement_nodes,
                         std::vector<double> values);
  double Evaluate(double speed_mps, double displacement_t) const;
  double max_speed_mps() const { return speed_step_mps_ * (speed_nodes_ - 1); }

 private:
  double EvaluateColumn(int column, double speed_mps) const;
  double speed_step_mps_ = 0.0, min_displacement_t_ = 0.0, displacement_step_t_ = 0.0;
  int speed_nodes_ = 0, displacement_nodes_ = 0;
  std::vector<double> values_, slopes_;
};

// HM evaluated once at every node of the table grid of the options: R_T/u^2, w and t (node 0,
// speed 0, takes the values of node 1). The resistance and the propulsion factors built from
// one tabulation are the same tables as those built from the hull and the options (the same
// ComputeHoltropMennen values), for one evaluation per node instead of three.
struct HoltropMennenTabulation {
  double speed_step_mps = 0.0;
  int speed_nodes = 0, displacement_nodes = 0;
  double min_displacement_t = 0.0, max_displacement_t = 0.0;
  // values[d * speed_nodes + i] at speed i * speed_step_mps, displacement node d
  std::vector<double> resistance_per_speed2, wake_fraction, thrust_deduction;
};
// Throws InputError if the hull or the options are invalid.
HoltropMennenTabulation TabulateHoltropMennen(const HullParticulars& hull,
                                              const HoltropMennenTableOptions& options);

// R_T of HM tabulated at construction over speed and displacement (SpeedDisplacementTable of
// R/u^2, which is nearly constant; below the first nonzero speed node R/u^2 is held).
// Accuracy (tested against direct evaluation, default options, ferry of domain.md 5.3):
// relative error below 0.05 % for u >= 1 m/s at any displacement between the conditions
// (measured 0.013 %; 0.008 % at a node displacement). With 9 displacement nodes it is 0.2 %.
// Negative speed: R(-u) = -R(u) (astern resistance of the same hull, an approximation).
// Throws InputError for |u| > max_speed_mps or a displacement outside the conditions.
class HoltropMennenResistance final : public ResistanceModel {
 public:
  // Throws InputError if the hull or the options are invalid.
  HoltropMennenResistance(const HullParticulars& hull, const HoltropMennenTableOptions& options);
  explicit HoltropMennenResistance(const HoltropMennenTabulation& tabulation);
  double Resistance(double ship_speed_mps, double displacement_t) const override;
  double max_speed_mps() const { return table_.max_speed_mps(); }

 private:
  double min_displacement_t_ = 0.0, max_displacement_t_ = 0.0;
  SpeedDisplacementTable table_;  // R/u^2 [N s^2/m^2]
};

// w and t of HM (twin-screw formulas, or the single-screw set of the options), tabulated like
// the resistance; below the first nonzero speed node the value at that node. |u| is used for
// negative speeds. Throws InputError outside the tabulated speed or displacement range.
class HoltropMennenPropulsionFactors final : public PropulsionFactors {
 public:
  HoltropMennenPropulsionFactors(const HullParticulars& hull,
                                 const HoltropMennenTableOptions& options);
  explicit HoltropMennenPropulsionFactors(const HoltropMennenTabulation& tabulation);
  double WakeFraction(double ship_speed_mps, double displacement_t) const override;
  double ThrustDeduction(double ship_speed_mps, double displacement_t) const override;

 private:
  void Check(double ship_speed_mps, double displacement_t) const;
  double min_displacement_t_ = 0.0, max_displacement_t_ = 0.0;
  SpeedDisplacementTable wake_, thrust_deduction_;
};

}  // namespace propsense::plant
