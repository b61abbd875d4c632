#include "propsense/plant/hydrodynamics/holtrop_mennen.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <utility>

#include "propsense/plant/units.h"
#include "propsense/train/error.h"

// Sources (see the header): HM 1982 = Holtrop & Mennen, Int. Shipbuilding Progress 29 (1982);
// H 1984 = Holtrop, Int. Shipbuilding Progress 31 (1984); FreeShip = markmal/freeship-plus-in-
// lazarus, CalculateResistanceFungLeib (1984 form factor, w, t, eta_R, roughness term). All
// formulas as collected and numerically checked in domain.md section 3.
#include "internal/param_check.h"

namespace propsense::plant {
namespace {

using internal::Fail;
using internal::NonNegative;
using internal::Num;
using internal::Positive;

// Everything of the method that does not depend on speed.
struct HullCoefficients {
  double length, beam, draught, draught_fore, draught_aft, volume;
  double cb, cp, cm, cwp, lcb;
  double wetted_surface, length_of_run, half_entrance_angle;
  double c1, c2, c3, c5, c7, c12, c13, c14, c15, c16, c17;
  double m1, m3, lambda;
  double form_factor;
  double bulb_emergence;
  // Speed-independent factors of the speed-dependent terms, computed here once per hull (a
  // table evaluates the speed terms at every node): the bulb's 0.11 exp(-3 P_B^-2) and
  // A_BT^1.5, c4 and the correlation allowance C_A.
  double bulb_resistance_scale, bulb_area_power;
  double c4, correlation_allowance;
};

double DraughtMean(const HoltropMennenInput& in) {
  return 0.5 * (in.draught_fore_m + in.draught_aft_m);
}

double LengthOfRun(double length, double cp, double lcb) {
  // L_R = L (1 - C_P + 0.06 C_P lcb / (4 C_P - 1))  (HM 1982)
  return length * (1.0 - cp + 0.06 * cp * lcb / (4.0 * cp - 1.0));
}

HullCoefficients ComputeHullCoefficients(const HoltropMennenInput& in,
                                         const HoltropMennenOptions& options) {
  HullCoefficients h{};
  h.length = in.length_waterline_m;
  h.beam = in.beam_m;
  h.draught_fore = in.draught_fore_m;
  h.draught_aft = in.draught_aft_m;
  h.draught = DraughtMean(in);
  h.volume = in.displaced_volume_m3;
  h.cm = in.midship_coefficient;
  h.cwp = in.waterplane_coefficient;
  h.lcb = in.lcb_percent;
  h.cb = h.volume / (h.length * h.beam * h.draught);  // C_B = vol / (L B T)
  h.cp = h.cb / h.cm;                                 // C_P = C_B / C_M
  const double L = h.length, B = h.beam, T = h.draught, cp = h.cp;

  h.wetted_surface = in.wetted_surface_m2 ? *in.wetted_surface_m2 : HoltropMennenWettedSurface(in);
  h.length_of_run = LengthOfRun(L, cp, h.lcb);
  h.half_entrance_angle =
      in.half_entrance_angle_deg ? *in.half_entrance_angle_deg : HoltropMennenHalfEntranceAngle(in);

  // Form factor.
  const double t_over_l = T / L;
  if (t_over_l > 0.05) {
    h.c12 = std::pow(t_over_l, 0.2228446);  // c12 for T/L > 0.05 (HM 1982)
  } else if (t_over_l > 0.02) {
    h.c12 = 48.20 * std::pow(t_over_l - 0.02, 2.078) + 0.479948;  // 0.02 < T/L < 0.05 (HM 1982)
  } else {
    h.c12 = 0.479948;  // T/L < 0.02 (HM 1982)
  }
  h.c13 = 1.0 + 0.003 * in.stern_shape_coefficient;  // c13 = 1 + 0.003 C_stern (HM 1982)
  h.c14 = 1.0 + 0.011 * in.stern_shape_coefficient;  // c14 = 1 + 0.011 C_stern (H 1984)
  if (options.form_factor == HoltropMennenForm::k1982) {
    // 1+k1 = c13 {0.93 + c12 (B/L_R)^0.92497 (0.95-C_P)^-0.521448 (1-C_P+0.0225 lcb)^0.6906}
    // (HM 1982)
    h.form_factor = h.c13 * (0.93 + h.c12 * std::pow(B / h.length_of_run, 0.92497) *
                                        std::pow(0.95 - cp, -0.521448) *
                                        std::pow(1.0 - cp + 0.0225 * h.lcb, 0.6906));
  } else {
    // 1+k1 = 0.93 + 0.487118 c14 (B/L)^1.06806 (T/L)^0.46106 (L/L_R)^0.121563
    //        (L^3/vol)^0.36486 (1-C_P)^-0.604247  (H 1984, as in FreeShip)
    h.form_factor = 0.93 + 0.487118 * h.c14 * std::pow(B / L, 1.06806) *
                               std::pow(T / L, 0.46106) *
                               std::pow(L / h.length_of_run, 0.121563) *
                               std::pow(L * L * L / h.volume, 0.36486) *
                               std::pow(1.0 - cp, -0.604247);
  }

  // Wave resistance coefficients.
  const double b_over_l = B / L;
  if (b_over_l < 0.11) {
    h.c7 = 0.229577 * std::pow(b_over_l, 0.33333);  // B/L < 0.11 (HM 1982)
  } else if (b_over_l <= 0.25) {
    h.c7 = b_over_l;  // 0.11 <= B/L <= 0.25 (HM 1982)
  } else {
    h.c7 = 0.5 - 0.0625 * L / B;  // B/L > 0.25 (HM 1982)
  }
  // c1 = 2223105 c7^3.78613 (T/B)^1.07961 (90 - i_E)^-1.37565  (HM 1982)
  h.c1 = 2223105.0 * std::pow(h.c7, 3.78613) * std::pow(T / B, 1.07961) *
         std::pow(90.0 - h.half_entrance_angle, -1.37565);
  const double abt = in.bulb_area_m2;
  if (abt > 0.0) {
    // c3 = 0.56 A_BT^1.5 / (B T (0.31 sqrt(A_BT) + T_F - h_B))  (HM 1982)
    h.c3 = 0.56 * std::pow(abt, 1.5) /
           (B * T * (0.31 * std::sqrt(abt) + h.draught_fore - in.bulb_centre_height_m));
    // P_B = 0.56 sqrt(A_BT) / (T_F - 1.5 h_B)  (HM 1982)
    h.bulb_emergence = 0.56 * std::sqrt(abt) / (h.draught_fore - 1.5 * in.bulb_centre_height_m);
    // The factors of R_B that do not depend on speed, as in EvaluateAtSpeed's R_B (HM 1982).
    h.bulb_resistance_scale = 0.11 * std::exp(-3.0 / (h.bulb_emergence * h.bulb_emergence));
    h.bulb_area_power = std::pow(abt, 1.5);
  } else {
    h.c3 = 0.0;
    h.bulb_emergence = 0.0;
    h.bulb_resistance_scale = 0.0;  // no bulb: R_B is not evaluated
    h.bulb_area_power = 0.0;
  }
  h.c2 = std::exp(-1.89 * std::sqrt(h.c3));  // c2 = exp(-1.89 sqrt(c3))  (HM 1982)
  h.c5 = 1.0 - 0.8 * in.transom_area_m2 / (B * T * h.cm);  // c5 = 1 - 0.8 A_T/(B T C_M) (HM 1982)
  if (cp < 0.8) {
    h.c16 = 8.07981 * cp - 13.8673 * cp * cp + 6.984388 * cp * cp * cp;  // C_P < 0.8 (HM 1982)
  } else {
    h.c16 = 1.73014 - 0.7067 * cp;  // C_P >= 0.8 (HM 1982)
  }
  // m1 = 0.0140407 L/T - 1.75254 vol^(1/3)/L - 4.79323 B/L - c16  (HM 1982)
  h.m1 = 0.0140407 * L / T - 1.75254 * std::cbrt(h.volume) / L - 4.79323 * B / L - h.c16;
  if (L / B < 12.0) {
    h.lambda = 1.446 * cp - 0.03 * L / B;  // lambda for L/B < 12 (HM 1982)
  } else {
    h.lambda = 1.446 * cp - 0.36;  // lambda for L/B >= 12 (HM 1982)
  }
  const double slenderness = L * L * L / h.volume;
  if (slenderness < 512.0) {
    h.c15 = -1.69385;  // L^3/vol < 512 (HM 1982; ydeos notes the print shows +1.69385, a typo)
  } else if (slenderness <= 1726.91) {
    h.c15 = -1.69385 + (L / std::cbrt(h.volume) - 8.0) / 2.36;  // 512..1726.91 (HM 1982)
  } else {
    h.c15 = 0.0;  // L^3/vol > 1726.91 (HM 1982)
  }
  // c17 = 6919.3 C_M^-1.3346 (vol/L^3)^2.00977 (L/B - 2)^1.40692  (H 1984)
  h.c17 = 6919.3 * std::pow(h.cm, -1.3346) * std::pow(h.volume / (L * L * L), 2.00977) *
          std::pow(L / B - 2.0, 1.40692);
  h.m3 = -7.2035 * std::pow(B / L, 0.326869) * std::pow(T / B, 0.605375);  // m3 (H 1984)

  // Correlation allowance (no speed in it).
  // c4 = T_F/L for T_F/L <= 0.04, else 0.04  (HM 1982)
  h.c4 = h.draught_fore / L <= 0.04 ? h.draught_fore / L : 0.04;
  if (in.correlation_allowance) {
    h.correlation_allowance = *in.correlation_allowance;
  } else {
    // C_A = 0.006 (L+100)^-0.16 - 0.00205 + 0.003 sqrt(L/7.5) C_B^4 c2 (0.04 - c4)  (HM 1982)
    h.correlation_allowance = 0.006 * std::pow(L + 100.0, -0.16) - 0.00205 +
                              0.003 * std::sqrt(L / 7.5) * std::pow(h.cb, 4) * h.c2 * (0.04 - h.c4);
  }
  if (in.hull_roughness_m && *in.hull_roughness_m > 150e-6) {
    // dC_A = (0.105 k_s^(1/3) - 0.005579) / L^(1/3) for k_s > 150 um (HM 1982, via FreeShip)
    h.correlation_allowance += (0.105 * std::cbrt(*in.hull_roughness_m) - 0.005579) / std::cbrt(L);
  }
  return h;
}

double M2(const HullCoefficients& h, double fn) {
  return h.c15 * h.cp * h.cp * std::exp(-0.1 / (fn * fn));  // m2 = c15 C_P^2 exp(-0.1 Fn^-2) (HM 1982)
}
double M4(const HullCoefficients& h, double fn) {
  return 0.4 * h.c15 * std::exp(-0.034 * std::pow(fn, -3.29));  // m4 (H 1984)
}

// R_W / (vol rho g) in the low-speed range (Fn <= 0.4):
// R_Wa = c1 c2 c5 vol rho g exp{m1 Fn^d + m cos(lambda Fn^-2)}, d = -0.9  (HM 1982 / H 1984)
double WaveLow(const HullCoefficients& h, double fn, HoltropMennenForm form) {
  const double m = form == HoltropMennenForm::k1982 ? M2(h, fn) : M4(h, fn);
  return h.c1 * h.c2 * h.c5 *
         std::exp(h.m1 * std::pow(fn, -0.9) + m * std::cos(h.lambda / (fn * fn)));
}
// High-speed range (Fn >= 0.55): R_Wb = c17 c2 c5 vol rho g exp{m3 Fn^d + m4 cos(lambda Fn^-2)}
// (H 1984)
double WaveHigh(const HullCoefficients& h, double fn) {
  return h.c17 * h.c2 * h.c5 *
         std::exp(h.m3 * std::pow(fn, -0.9) + M4(h, fn) * std::cos(h.lambda / (fn * fn)));
}
double WaveOverWeight(const HullCoefficients& h, double fn, HoltropMennenForm form) {
  if (fn <= 0.4) return WaveLow(h, fn, form);
  if (fn >= 0.55) return WaveHigh(h, fn);
  // R_W = R_Wa(0.4) + (20 Fn - 8)/3 [R_Wb(0.55) - R_Wa(0.4)]  (H 1984)
  const double low = WaveLow(h, 0.4, form);
  return low + (20.0 * fn - 8.0) / 3.0 * (WaveHigh(h, 0.55) - low);
}

}  // namespace

const char* ToString(HoltropMennenForm form) {
  return form == HoltropMennenForm::k1982 ? "1982" : "1984";
}
bool FromString(std::string_view text, HoltropMennenForm* form) {
  if (text == "1982") {
    *form = HoltropMennenForm::k1982;
  } else if (text == "1984") {
    *form = HoltropMennenForm::k1984;
  } else {
    return false;
  }
  return true;
}
const char* ToString(SingleScrewFactors set) {
  return set == SingleScrewFactors::k1984 ? "1984" : "older";
}
bool FromString(std::string_view text, SingleScrewFactors* set) {
  if (text == "1984") {
    *set = SingleScrewFactors::k1984;
  } else if (text == "older") {
    *set = SingleScrewFactors::kOlder;
  } else {
    return false;
  }
  return true;
}

bool HoltropMennenOptions::IsValid(std::string* error) const {
  if (!Positive(gravity_mps2)) return Fail(error, "gravity_mps2 must be > 0, got " + Num(gravity_mps2));
  return true;
}

bool HoltropMennenInput::IsValid(std::string* error) const {
  const std::pair<const char*, double> positives[] = {
      {"length_waterline_m", length_waterline_m},   {"beam_m", beam_m},
      {"draught_fore_m", draught_fore_m},           {"draught_aft_m", draught_aft_m},
      {"displaced_volume_m3", displaced_volume_m3}, {"midship_coefficient", midship_coefficient},
      {"waterplane_coefficient", waterplane_coefficient},
      {"propeller_diameter_m", propeller_diameter_m},
      {"water_density_kgpm3", water_density_kgpm3},
      {"kinematic_viscosity_m2ps", kinematic_viscosity_m2ps}};
  for (const auto& [name, value] : positives) {
    if (!Positive(value)) return Fail(error, std::string(name) + " must be > 0, got " + Num(value));
  }
  const std::pair<const char*, double> non_negatives[] = {
      {"bulb_area_m2", bulb_area_m2},
      {"bulb_centre_height_m", bulb_centre_height_m},
      {"transom_area_m2", transom_area_m2},
      {"appendage_area_m2", appendage_area_m2}};
  for (const auto& [name, value] : non_negatives) {
    if (!NonNegative(value)) {
      return Fail(error, std::string(name) + " must be >= 0, got " + Num(value));
    }
  }
  if (!std::isfinite(lcb_percent) || std::abs(lcb_percent) > 10.0) {
    return Fail(error, "lcb_percent must be within [-10, 10] % of L, got " + Num(lcb_percent));
  }
  if (!std::isfinite(stern_shape_coefficient) || stern_shape_coefficient < -25.0 ||
      stern_shape_coefficient > 10.0) {
    return Fail(error, "stern_shape_coefficient must be within [-25, 10], got " +
                           Num(stern_shape_coefficient));
  }
  if (midship_coefficient > 1.0) {
    return Fail(error, "midship_coefficient must be <= 1, got " + Num(midship_coefficient));
  }
  if (waterplane_coefficient > 1.0) {
    return Fail(error, "waterplane_coefficient must be <= 1, got " + Num(waterplane_coefficient));
  }
  const double cb = displaced_volume_m3 / (length_waterline_m * beam_m * DraughtMean(*this));
  if (cb >= midship_coefficient) {
    return Fail(error, "displaced_volume_m3 gives C_B = " + Num(cb) +
                           ", which must be < midship_coefficient " + Num(midship_coefficient));
  }
  if (bulb_area_m2 > 0.0 && (bulb_centre_height_m <= 0.0 || bulb_centre_height_m >= draught_fore_m)) {
    return Fail(error, "bulb_centre_height_m must be in (0, draught_fore_m) with a bulb, got " +
                           Num(bulb_centre_height_m));
  }
  if (appendage_area_m2 > 0.0 && !(appendage_form_factor >= 1.0)) {
    return Fail(error, "appendage_form_factor (1+k2) must be >= 1 when appendage_area_m2 > 0, got " +
                           Num(appendage_form_factor));
  }
  if (propeller_count != 1 && propeller_count != 2) {
    return Fail(error, "propeller_count must be 1 or 2, got " + std::to_string(propeller_count));
  }
  if (wetted_surface_m2 && !Positive(*wetted_surface_m2)) {
    return Fail(error, "wetted_surface_m2 must be > 0 when given, got " + Num(*wetted_surface_m2));
  }
  if (half_entrance_angle_deg &&
      !(std::isfinite(*half_entrance_angle_deg) && *half_entrance_angle_deg > 0.0 &&
        *half_entrance_angle_deg < 90.0)) {
    return Fail(error, "half_entrance_angle_deg must be in (0, 90) when given, got " +
                           Num(*half_entrance_angle_deg));
  }
  if (correlation_allowance && !std::isfinite(*correlation_allowance)) {
    return Fail(error, "correlation_allowance must be finite when given");
  }
  if (hull_roughness_m && !NonNegative(*hull_roughness_m)) {
    return Fail(error, "hull_roughness_m must be >= 0 when given, got " + Num(*hull_roughness_m));
  }
  if (expanded_area_ratio && !Positive(*expanded_area_ratio)) {
    return Fail(error, "expanded_area_ratio must be > 0 when given, got " + Num(*expanded_area_ratio));
  }
  if (pitch_ratio && !NonNegative(*pitch_ratio)) {
    return Fail(error, "pitch_ratio must be >= 0 when given, got " + Num(*pitch_ratio));
  }
  if (bow_thruster_diameter_m.has_value() != bow_thruster_opening_coefficient.has_value()) {
    return Fail(error, "bow_thruster_diameter_m and bow_thruster_opening_coefficient must be "
                       "given together");
  }
  if (bow_thruster_diameter_m && !Positive(*bow_thruster_diameter_m)) {
    return Fail(error, "bow_thruster_diameter_m must be > 0 when given, got " +
                           Num(*bow_thruster_diameter_m));
  }
  if (bow_thruster_opening_coefficient && !Positive(*bow_thruster_opening_coefficient)) {
    return Fail(error, "bow_thruster_opening_coefficient must be > 0 when given, got " +
                           Num(*bow_thruster_opening_coefficient));
  }
  return true;
}

double IttcFrictionCoefficient(double reynolds_number) {
  const double x = std::log10(reynolds_number) - 2.0;
  return 0.075 / (x * x);  // C_F = 0.075 / (log10 Rn - 2)^2  (ITTC 1957)
}

double HoltropMennenWettedSurface(const HoltropMennenInput& in) {
  const double L = in.length_waterline_m, B = in.beam_m, T = DraughtMean(in);
  const double cb = in.displaced_volume_m3 / (L * B * T);
  const double cm = in.midship_coefficient;
  // S = L(2T+B) sqrt(C_M) (0.453 + 0.4425 C_B - 0.2862 C_M - 0.003467 B/T + 0.3696 C_WP)
  //     + 2.38 A_BT / C_B  (HM 1982)
  return L * (2.0 * T + B) * std::sqrt(cm) *
             (0.453 + 0.4425 * cb - 0.2862 * cm - 0.003467 * B / T +
              0.3696 * in.waterplane_coefficient) +
         2.38 * in.bulb_area_m2 / cb;
}

double HoltropMennenHalfEntranceAngle(const HoltropMennenInput& in) {
  const double L = in.length_waterline_m, B = in.beam_m, T = DraughtMean(in);
  const double cb = in.displaced_volume_m3 / (L * B * T);
  const double cp = cb / in.midship_coefficient;
  const double lcb = in.lcb_percent;
  const double lr = LengthOfRun(L, cp, lcb);
  // i_E = 1 + 89 exp{-(L/B)^0.80856 (1-C_WP)^0.30484 (1-C_P-0.0225 lcb)^0.6367
  //       (L_R/B)^0.34574 (100 vol/L^3)^0.16302}  (HM 1982)
  return 1.0 + 89.0 * std::exp(-std::pow(L / B, 0.80856) *
                               std::pow(1.0 - in.waterplane_coefficient, 0.30484) *
                               std::pow(1.0 - cp - 0.0225 * lcb, 0.6367) *
                               std::pow(lr / B, 0.34574) *
                               std::pow(100.0 * in.displaced_volume_m3 / (L * L * L), 0.16302));
}

namespace {

void CheckHoltropMennenArguments(const HoltropMennenInput& input,
                                 const HoltropMennenOptions& options) {
  std::string error;
  if (!input.IsValid(&error)) throw InputError("Holtrop-Mennen input: " + error);
  if (!options.IsValid(&error)) throw InputError("Holtrop-Mennen options: " + error);
}

// The speed-dependent part of ComputeHoltropMennen, for valid arguments and the hull's
// coefficients (split off so that a table computes the coefficients once per loading).
HoltropMennenResult EvaluateAtSpeed(const HoltropMennenInput& input, const HullCoefficients& h,
                                    double ship_speed_mps, const HoltropMennenOptions& options);

}  // namespace

HoltropMennenResult ComputeHoltropMennen(const HoltropMennenInput& input, double ship_speed_mps,
                                         const HoltropMennenOptions& options) {
  CheckHoltropMennenArguments(input, options);
  if (!Positive(ship_speed_mps)) {
    throw InputError("Holtrop-Mennen: ship_speed_mps must be > 0, got " + Num(ship_speed_mps));
  }
  return EvaluateAtSpeed(input, ComputeHullCoefficients(input, options), ship_speed_mps, options);
}

namespace {

HoltropMennenResult EvaluateAtSpeed(const HoltropMennenInput& input, const HullCoefficients& h,
                                    double ship_speed_mps, const HoltropMennenOptions& options) {
  const double V = ship_speed_mps, g = options.gravity_mps2, rho = input.water_density_kgpm3;
  const double L = h.length, B = h.beam, T = h.draught;
  const double dynamic_pressure = 0.5 * rho * V * V;

  HoltropMennenResult r;
  r.block_coefficient = h.cb;
  r.prismatic_coefficient = h.cp;
  r.wetted_surface_m2 = h.wetted_surface;
  r.length_of_run_m = h.length_of_run;
  r.half_entrance_angle_deg = h.half_entrance_angle;
  r.c1 = h.c1;
  r.c2 = h.c2;
  r.c3 = h.c3;
  r.c5 = h.c5;
  r.c7 = h.c7;
  r.c12 = h.c12;
  r.c13 = h.c13;
  r.c14 = h.c14;
  r.c15 = h.c15;
  r.c16 = h.c16;
  r.c17 = h.c17;
  r.m1 = h.m1;
  r.m3 = h.m3;
  r.lambda = h.lambda;
  r.form_factor_1k1 = h.form_factor;
  r.bulb_emergence = h.bulb_emergence;

  r.froude_number = V / std::sqrt(g * L);                // Fn = V / sqrt(g L)
  r.reynolds_number = V * L / input.kinematic_viscosity_m2ps;  // Rn = V L / nu
  const double fn = r.froude_number;
  r.m2 = M2(h, fn);
  r.m4 = M4(h, fn);

  r.frictional_coefficient = IttcFrictionCoefficient(r.reynolds_number);
  r.frictional_n = dynamic_pressure * h.wetted_surface * r.frictional_coefficient;  // R_F (HM 1982)
  // R_APP = 1/2 rho V^2 S_APP (1+k2)_eq C_F  (HM 1982)
  r.appendage_n = dynamic_pressure * input.appendage_area_m2 * input.appendage_form_factor *
                  r.frictional_coefficient;
  if (input.bow_thruster_diameter_m) {
    const double d_bt = *input.bow_thruster_diameter_m;
    // R_BTO = rho V^2 pi d^2 C_BTO, added to R_APP  (HM 1982)
    r.bow_thruster_n = rho * V * V * kPi * d_bt * d_bt * *input.bow_thruster_opening_coefficient;
    r.appendage_n += r.bow_thruster_n;
  }
  r.wave_n = WaveOverWeight(h, fn, options.wave_low_speed) * h.volume * rho * g;

  if (input.bulb_area_m2 > 0.0) {
    const double abt = input.bulb_area_m2;
    // Fn_i = V / sqrt(g (T_F - h_B - 0.25 sqrt(A_BT)) + 0.15 V^2)  (HM 1982)
    r.bulb_froude_number =
        V / std::sqrt(g * (h.draught_fore - input.bulb_centre_height_m - 0.25 * std::sqrt(abt)) +
                      0.15 * V * V);
    const double fni = r.bulb_froude_number;
    // R_B = 0.11 exp(-3 P_B^-2) Fn_i^3 A_BT^1.5 rho g / (1 + Fn_i^2)  (HM 1982)
    r.bulb_n = h.bulb_resistance_scale * fni * fni * fni * h.bulb_area_power * rho * g /
               (1.0 + fni * fni);
  }
  if (input.transom_area_m2 > 0.0) {
    const double at = input.transom_area_m2;
    // Fn_T = V / sqrt(2 g A_T / (B + B C_WP))  (HM 1982)
    r.transom_froude_number = V / std::sqrt(2.0 * g * at / (B + B * h.cwp));
    // c6 = 0.2 (1 - 0.2 Fn_T) for Fn_T < 5, else 0  (HM 1982)
    r.c6 = r.transom_froude_number < 5.0 ? 0.2 * (1.0 - 0.2 * r.transom_froude_number) : 0.0;
    r.transom_n = dynamic_pressure * at * r.c6;  // R_TR = 1/2 rho V^2 A_T c6  (HM 1982)
  }

  r.c4 = h.c4;
  r.correlation_allowance = h.correlation_allowance;
  // R_A = 1/2 rho V^2 S C_A (HM 1982); optionally with S + S_APP, as the published example.
  const double correlation_area =
      h.wetted_surface + (options.correlation_area_includes_appendages ? input.appendage_area_m2 : 0.0);
  r.correlation_n = dynamic_pressure * correlation_area * r.correlation_allowance;

  // R_T = R_F (1+k1) + R_APP + R_W + R_B + R_TR + R_A  (HM 1982)
  r.total_n = r.frictional_n * r.form_factor_1k1 + r.appendage_n + r.wave_n + r.bulb_n +
              r.transom_n + r.correlation_n;

  // Propulsion factors.
  const double D = input.propeller_diameter_m, ta = h.draught_aft, cp = h.cp, cb = h.cb;
  const double cstern = input.stern_shape_coefficient, lcb = h.lcb;
  // C_V = (1+k1) C_F + C_A  (HM 1982)
  r.viscous_coefficient = r.form_factor_1k1 * r.frictional_coefficient + r.correlation_allowance;
  const double cv = r.viscous_coefficient;
  r.cp1 = 1.45 * cp - 0.315 - 0.0225 * lcb;  // C_P1 = 1.45 C_P - 0.315 - 0.0225 lcb (HM 1982)
  if (B / ta < 5.0) {
    r.c8 = B * h.wetted_surface / (L * D * ta);  // c8 for B/T_A < 5 (HM 1982)
  } else {
    // c8 = S (7 B/T_A - 25) / (L D (B/T_A - 3)) for B/T_A >= 5 (HM 1982)
    r.c8 = h.wetted_surface * (7.0 * B / ta - 25.0) / (L * D * (B / ta - 3.0));
  }
  r.c9 = r.c8 < 28.0 ? r.c8 : 32.0 - 16.0 / (r.c8 - 24.0);  // c9 (HM 1982)
  // c11 = T_A/D for T_A/D < 2, else 0.0833333 (T_A/D)^3 + 1.33333  (HM 1982)
  r.c11 = ta / D < 2.0 ? ta / D : 0.0833333 * std::pow(ta / D, 3) + 1.33333;
  r.c20 = 1.0 + 0.015 * cstern;  // c20 = 1 + 0.015 C_stern (H 1984, p. 273)
  if (cp < 0.7) {
    // c19 = 0.12997/(0.95-C_B) - 0.11056/(0.95-C_P) for C_P < 0.7 (H 1984, p. 273)
    r.c19 = 0.12997 / (0.95 - cb) - 0.11056 / (0.95 - cp);
  } else {
    // c19 = 0.18567/(1.3571-C_M) - 0.71276 + 0.38648 C_P otherwise (H 1984, p. 273)
    r.c19 = 0.18567 / (1.3571 - h.cm) - 0.71276 + 0.38648 * cp;
  }
  // c10 = B/L for L/B > 5.2, else 0.25 - 0.003328402/(B/L - 0.134615385)  (HM 1982)
  r.c10 = L / B > 5.2 ? B / L : 0.25 - 0.003328402 / (B / L - 0.134615385);

  if (input.propeller_count == 2) {
    // w = 0.3095 C_B + 10 C_V C_B - 0.23 D / sqrt(B T)  (twin screw, HM 1982)
    r.wake_fraction = 0.3095 * cb + 10.0 * cv * cb - 0.23 * D / std::sqrt(B * T);
    // t = 0.325 C_B - 0.1885 D / sqrt(B T)  (twin screw, HM 1982)
    r.thrust_deduction = 0.325 * cb - 0.1885 * D / std::sqrt(B * T);
    if (input.pitch_ratio) {
      // eta_R = 0.9737 + 0.111 (C_P - 0.0225 lcb) - 0.06325 P/D  (twin screw, HM 1982)
      r.relative_rotative_efficiency =
          0.9737 + 0.111 * (cp - 0.0225 * lcb) - 0.06325 * *input.pitch_ratio;
    }
  } else {
    if (options.single_screw_factors == SingleScrewFactors::k1984) {
      // w = c9 c20 C_V (L/T_A) (0.050776 + 0.93405 c11 C_V/(1-C_P1))
      //     + 0.27915 c20 sqrt(B/(L(1-C_P1))) + c19 c20  (H 1984, p. 273)
      r.wake_fraction =
          r.c9 * r.c20 * cv * (L / ta) * (0.050776 + 0.93405 * r.c11 * cv / (1.0 - r.cp1)) +
          0.27915 * r.c20 * std::sqrt(B / (L * (1.0 - r.cp1))) + r.c19 * r.c20;
      // t = 0.25014 (B/L)^0.28956 (sqrt(B T)/D)^0.2624 / (1-C_P+0.0225 lcb)^0.01762
      //     + 0.0015 C_stern  (H 1984)
      r.thrust_deduction = 0.25014 * std::pow(B / L, 0.28956) *
                               std::pow(std::sqrt(B * T) / D, 0.2624) /
                               std::pow(1.0 - cp + 0.0225 * lcb, 0.01762) +
                           0.0015 * cstern;
    } else {
      // w = c9 C_V (L/T_A)(0.0661875 + 1.21756 c11 C_V/(1-C_P1)) + 0.24558 sqrt(B/(L(1-C_P1)))
      //     - 0.09726/(0.95-C_P) + 0.11434/(0.95-C_B) + 0.75 C_stern C_V + 0.002 C_stern
      //     (older set, attributed to HM 1982)
      r.wake_fraction = r.c9 * cv * (L / ta) * (0.0661875 + 1.21756 * r.c11 * cv / (1.0 - r.cp1)) +
                        0.24558 * std::sqrt(B / (L * (1.0 - r.cp1))) - 0.09726 / (0.95 - cp) +
                        0.11434 / (0.95 - cb) + 0.75 * cstern * cv + 0.002 * cstern;
      // t = 0.001979 L/(B - B C_P1) + 1.0585 c10 - 0.00524 - 0.1418 D^2/(B T) + 0.0015 C_stern
      //     (older set, attributed to HM 1982)
      r.thrust_deduction = 0.001979 * L / (B - B * r.cp1) + 1.0585 * r.c10 - 0.00524 -
                           0.1418 * D * D / (B * T) + 0.0015 * cstern;
    }
    if (input.expanded_area_ratio) {
      // eta_R = 0.9922 - 0.05908 A_E/A_0 + 0.07424 (C_P - 0.0225 lcb)  (single screw, HM 1982)
      r.relative_rotative_efficiency =
          0.9922 - 0.05908 * *input.expanded_area_ratio + 0.07424 * (cp - 0.0225 * lcb);
    }
  }
  return r;
}

}  // namespace

HoltropMennenInput MakeHoltropMennenInput(const HullParticulars& hull,
                                          const LoadingCondition& condition) {
  HoltropMennenInput in;
  in.length_waterline_m = condition.length_waterline_m;
  in.beam_m = hull.beam_m;
  in.draught_fore_m = condition.draught_fore_m;
  in.draught_aft_m = condition.draught_aft_m;
  if (condition.wetted_surface_m2 > 0.0) in.wetted_surface_m2 = condition.wetted_surface_m2;
  // vol = displacement / rho (displacement in t, rho in kg/m^3)
  in.displaced_volume_m3 = condition.displacement_t * 1000.0 / hull.water_density_kgpm3;
  in.lcb_percent = condition.lcb_percent;
  in.midship_coefficient = condition.midship_coefficient;
  in.waterplane_coefficient = condition.waterplane_coefficient;
  in.bulb_area_m2 = condition.bulb_area_m2;
  in.bulb_centre_height_m = condition.bulb_centre_height_m;
  in.transom_area_m2 = condition.transom_area_m2;
  in.appendage_area_m2 = hull.appendage_area_m2;
  in.appendage_form_factor = hull.appendage_form_factor;
  in.stern_shape_coefficient = hull.stern_shape_coefficient;
  in.propeller_diameter_m = hull.propeller_diameter_m;
  in.propeller_count = hull.propeller_count;
  in.water_density_kgpm3 = hull.water_density_kgpm3;
  in.kinematic_viscosity_m2ps = hull.kinematic_viscosity_m2ps;
  return in;
}

// ---- Validity ---------------------------------------------------------------------------------

const char* ToString(HoltropShipType type) {
  switch (type) {
    case HoltropShipType::kTankerBulkCarrier: return "tanker_bulk_carrier";
    case HoltropShipType::kTrawlerCoasterTug: return "trawler_coaster_tug";
    case HoltropShipType::kContainerShip: return "container_ship";
    case HoltropShipType::kCargoShip: return "cargo_ship";
    case HoltropShipType::kRoRoFerry: return "roro_ferry";
  }
  return "unknown";
}
bool FromString(std::string_view text, HoltropShipType* type) {
  for (HoltropShipType t : {HoltropShipType::kTankerBulkCarrier, HoltropShipType::kTrawlerCoasterTug,
                            HoltropShipType::kContainerShip, HoltropShipType::kCargoShip,
                            HoltropShipType::kRoRoFerry}) {
    if (text == ToString(t)) {
      *type = t;
      return true;
    }
  }
  return false;
}

HoltropValidityRange HoltropMennenValidityRange(HoltropShipType type) {
  // Ranges of HM 1982 per ship type, as quoted in the ydeos docstring (domain.md 3.7).
  switch (type) {
    case HoltropShipType::kTankerBulkCarrier: return {0.24, 0.73, 0.85, 5.1, 7.1, 2.4, 3.2};
    case HoltropShipType::kTrawlerCoasterTug: return {0.38, 0.55, 0.65, 3.9, 6.3, 2.1, 3.0};
    case HoltropShipType::kContainerShip: return {0.45, 0.55, 0.67, 6.0, 9.5, 3.0, 4.0};
    case HoltropShipType::kCargoShip: return {0.30, 0.56, 0.75, 5.3, 8.0, 2.4, 4.0};
    case HoltropShipType::kRoRoFerry: return {0.35, 0.55, 0.67, 5.3, 8.0, 3.2, 4.0};
  }
  return {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
}

std::string ValidityIssue::ToString() const {
  return parameter + " = " + Num(value) + " outside [" + Num(min) + ", " + Num(max) + "]";
}

std::vector<ValidityIssue> CheckHoltropMennenValidity(const HoltropMennenInput& input,
                                                      double max_speed_mps,
                                                      HoltropShipType type) {
  const HoltropValidityRange range = HoltropMennenValidityRange(type);
  const double L = input.length_waterline_m, B = input.beam_m, T = DraughtMean(input);
  const double cp = input.displaced_volume_m3 / (L * B * T) / input.midship_coefficient;
  const double fn = max_speed_mps / std::sqrt(9.81 * L);  // Fn = V / sqrt(g L), g as HM 1982
  std::vector<ValidityIssue> issues;
  auto check = [&issues](const char* name, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi)) issues.push_back({name, value, lo, hi});
  };
  check("Fn", fn, 0.0, range.max_froude_number);
  check("C_P", cp, range.min_prismatic, range.max_prismatic);
  check("L/B", L / B, range.min_length_beam, range.max_length_beam);
  check("B/T", B / T, range.min_beam_draught, range.max_beam_draught);
  return issues;
}

std::vector<ValidityIssue> CheckHoltropMennenValidity(const HullParticulars& hull,
                                                      double max_speed_mps,
                                                      HoltropShipType type) {
  std::vector<ValidityIssue> issues;
  for (std::size_t i = 0; i < hull.conditions.size(); ++i) {
    for (ValidityIssue issue : CheckHoltropMennenValidity(
             MakeHoltropMennenInput(hull, hull.conditions[i]), max_speed_mps, type)) {
      issue.parameter = "conditions[" + std::to_string(i) + "]." + issue.parameter;
      issues.push_back(std::move(issue));
    }
  }
  return issues;
}

// ---- Tables -----------------------------------------------------------------------------------

SpeedDisplacementTable::SpeedDisplacementTable(double speed_step_mps, int speed_nodes,
                                               double min_displacement_t,
                                               double max_displacement_t, int displacement_nodes,
                                               std::vector<double> values)
    : speed_step_mps_(speed_step_mps),
      min_displacement_t_(min_displacement_t),
      displacement_step_t_(displacement_nodes > 1
                               ? (max_displacement_t - min_displacement_t) / (displacement_nodes - 1)
                               : 0.0),
      speed_nodes_(speed_nodes),
      displacement_nodes_(displacement_nodes),
      values_(std::move(values)),
      slopes_(values_.size(), 0.0) {
  if (speed_nodes_ < 2 || displacement_nodes_ < 1 ||
      values_.size() != static_cast<std::size_t>(speed_nodes_) * displacement_nodes_ ||
      !(speed_step_mps_ > 0.0)) {
    throw InputError("SpeedDisplacementTable: inconsistent grid");
  }
  const double h = speed_step_mps_;
  for (int d = 0; d < displacement_nodes_; ++d) {
    const double* y = values_.data() + static_cast<std::size_t>(d) * speed_nodes_;
    double* m = slopes_.data() + static_cast<std::size_t>(d) * speed_nodes_;
    // Monotone piecewise cubic Hermite slopes (Fritsch & Carlson 1980; harmonic mean of the
    // neighbouring secants on a uniform grid, zero at local extrema; one-sided at the ends).
    for (int i = 0; i < speed_nodes_; ++i) {
      if (i == 0) {
        m[i] = (y[1] - y[0]) / h;
      } else if (i == speed_nodes_ - 1) {
        m[i] = (y[i] - y[i - 1]) / h;
      } else {
        const double left = (y[i] - y[i - 1]) / h, right = (y[i + 1] - y[i]) / h;
        m[i] = left * right > 0.0 ? 2.0 / (1.0 / left + 1.0 / right) : 0.0;
      }
    }
  }
}

double SpeedDisplacementTable::EvaluateColumn(int column, double speed_mps) const {
  const double* y = values_.data() + static_cast<std::size_t>(column) * speed_nodes_;
  const double* m = slopes_.data() + static_cast<std::size_t>(column) * speed_nodes_;
  const double x = std::clamp(speed_mps / speed_step_mps_, 0.0, static_cast<double>(speed_nodes_ - 1));
  const int i = std::min(static_cast<int>(x), speed_nodes_ - 2);
  const double s = x - i, s2 = s * s, s3 = s2 * s;
  const double h = speed_step_mps_;
  // Cubic Hermite basis on [x_i, x_i+1].
  return (2.0 * s3 - 3.0 * s2 + 1.0) * y[i] + (s3 - 2.0 * s2 + s) * h * m[i] +
         (-2.0 * s3 + 3.0 * s2) * y[i + 1] + (s3 - s2) * h * m[i + 1];
}

double SpeedDisplacementTable::Evaluate(double speed_mps, double displacement_t) const {
  if (displacement_nodes_ == 1) return EvaluateColumn(0, speed_mps);
  const double x = std::clamp((displacement_t - min_displacement_t_) / displacement_step_t_, 0.0,
                              static_cast<double>(displacement_nodes_ - 1));
  const int d = std::min(static_cast<int>(x), displacement_nodes_ - 2);
  const double f = x - d;
  return (1.0 - f) * EvaluateColumn(d, speed_mps) + f * EvaluateColumn(d + 1, speed_mps);
}

bool HoltropMennenTableOptions::IsValid(std::string* error) const {
  if (!Positive(max_speed_mps)) {
    return Fail(error, "max_speed_mps must be > 0 (required), got " + Num(max_speed_mps));
  }
  if (!Positive(speed_step_mps) || speed_step_mps > max_speed_mps) {
    return Fail(error, "speed_step_mps must be in (0, max_speed_mps], got " + Num(speed_step_mps));
  }
  if (displacement_nodes < 2) {
    return Fail(error, "displacement_nodes must be >= 2, got " + std::to_string(displacement_nodes));
  }
  std::string method_error;
  if (!method.IsValid(&method_error)) return Fail(error, "method." + method_error);
  return true;
}

namespace {

struct Grid {
  int speed_nodes = 0, displacement_nodes = 0;
  double speed_step = 0.0, min_displacement = 0.0, max_displacement = 0.0;
};

Grid MakeGrid(const HullParticulars& hull, const HoltropMennenTableOptions& options,
              const char* what) {
  std::string error;
  if (!hull.IsValid(&error)) throw InputError(std::string(what) + ": hull." + error);
  if (!options.IsValid(&error)) throw InputError(std::string(what) + ": options." + error);
  Grid g;
  g.speed_nodes = static_cast<int>(std::ceil(options.max_speed_mps / options.speed_step_mps - 1e-9)) + 1;
  g.speed_step = options.max_speed_mps / (g.speed_nodes - 1);
  g.min_displacement = hull.min_displacement_t();
  g.max_displacement = hull.max_displacement_t();
  g.displacement_nodes = g.max_displacement > g.min_displacement ? options.displacement_nodes : 1;
  return g;
}

// HM at every grid node: the hull's coefficients once per displacement node, the speed terms
// once per node (the same values as ComputeHoltropMennen node by node); node 0 (speed 0) takes
// the values of node 1.
HoltropMennenTabulation Tabulate(const HullParticulars& hull,
                                 const HoltropMennenTableOptions& options, const Grid& g) {
  HoltropMennenTabulation t;
  t.speed_step_mps = g.speed_step;
  t.speed_nodes = g.speed_nodes;
  t.displacement_nodes = g.displacement_nodes;
  t.min_displacement_t = g.min_displacement;
  t.max_displacement_t = g.max_displacement;
  const std::size_t size = static_cast<std::size_t>(g.speed_nodes) * g.displacement_nodes;
  t.resistance_per_speed2.resize(size);
  t.wake_fraction.resize(size);
  t.thrust_deduction.resize(size);
  for (int d = 0; d < g.displacement_nodes; ++d) {
    const double displacement =
        g.displacement_nodes == 1
            ? g.min_displacement
            : g.min_displacement + (g.max_displacement - g.min_displacement) * d /
                                       (g.displacement_nodes - 1);
    const HoltropMennenInput input = MakeHoltropMennenInput(hull, hull.AtDisplacement(displacement));
    CheckHoltropMennenArguments(input, options.method);
    const HullCoefficients coefficients = ComputeHullCoefficients(input, options.method);
    const std::size_t column = static_cast<std::size_t>(d) * g.speed_nodes;
    for (int i = 1; i < g.speed_nodes; ++i) {
      const double speed = g.speed_step * i;  // > 0: the options' step is positive
      const HoltropMennenResult r = EvaluateAtSpeed(input, coefficients, speed, options.method);
      t.resistance_per_speed2[column + i] = r.total_n / (speed * speed);
      t.wake_fraction[column + i] = r.wake_fraction;
      t.thrust_deduction[column + i] = r.thrust_deduction;
    }
    t.resistance_per_speed2[column] = t.resistance_per_speed2[column + 1];
    t.wake_fraction[column] = t.wake_fraction[column + 1];
    t.thrust_deduction[column] = t.thrust_deduction[column + 1];
  }
  return t;
}

void CheckRange(const char* what, double speed_mps, double max_speed_mps, double displacement_t,
                double min_displacement_t, double max_displacement_t) {
  if (!(std::abs(speed_mps) <= max_speed_mps)) {
    throw InputError(std::string(what) + ": ship_speed_mps " + Num(speed_mps) +
                     " outside the tabulated range [-" + Num(max_speed_mps) + ", " +
                     Num(max_speed_mps) + "]");
  }
  const double tolerance = 1e-9 * max_displacement_t;
  if (!(displacement_t >= min_displacement_t - tolerance &&
        displacement_t <= max_displacement_t + tolerance)) {
    throw InputError(std::string(what) + ": displacement_t " + Num(displacement_t) +
                     " outside the loading conditions [" + Num(min_displacement_t) + ", " +
                     Num(max_displacement_t) + "]");
  }
}

}  // namespace

HoltropMennenTabulation TabulateHoltropMennen(const HullParticulars& hull,
                                              const HoltropMennenTableOptions& options) {
  return Tabulate(hull, options, MakeGrid(hull, options, "Holtrop-Mennen tables"));
}

HoltropMennenResistance::HoltropMennenResistance(const HullParticulars& hull,
                                                 const HoltropMennenTableOptions& options)
    : HoltropMennenResistance(
          Tabulate(hull, options, MakeGrid(hull, options, "HoltropMennenResistance"))) {}

HoltropMennenResistance::HoltropMennenResistance(const HoltropMennenTabulation& t)
    : min_displacement_t_(t.min_displacement_t),
      max_displacement_t_(t.max_displacement_t),
      table_(t.speed_step_mps, t.speed_nodes, t.min_displacement_t, t.max_displacement_t,
             t.displacement_nodes, t.resistance_per_speed2) {}

double HoltropMennenResistance::Resistance(double ship_speed_mps, double displacement_t) const {
  CheckRange("HoltropMennenResistance", ship_speed_mps, table_.max_speed_mps(), displacement_t,
             min_displacement_t_, max_displacement_t_);
  const double u = std::abs(ship_speed_mps);
  // R = (R/u^2) u |u|: the sign of the ship speed (astern assumed symmetric).
  return table_.Evaluate(u, displacement_t) * ship_speed_mps * u;
}

HoltropMennenPropulsionFactors::HoltropMennenPropulsionFactors(
    const HullParticulars& hull, const HoltropMennenTableOptions& options)
    : HoltropMennenPropulsionFactors(
          Tabulate(hull, options, MakeGrid(hull, options, "HoltropMennenPropulsionFactors"))) {}

HoltropMennenPropulsionFactors::HoltropMennenPropulsionFactors(const HoltropMennenTabulation& t)
    : min_displacement_t_(t.min_displacement_t),
      max_displacement_t_(t.max_displacement_t),
      wake_(t.speed_step_mps, t.speed_nodes, t.min_displacement_t, t.max_displacement_t,
            t.displacement_nodes, t.wake_fraction),
      thrust_deduction_(t.speed_step_mps, t.speed_nodes, t.min_displacement_t,
                        t.max_displacement_t, t.displacement_nodes, t.thrust_deduction) {}

void HoltropMennenPropulsionFactors::Check(double ship_speed_mps, double displacement_t) const {
  CheckRange("HoltropMennenPropulsionFactors", ship_speed_mps, wake_.max_speed_mps(),
             displacement_t, min_displacement_t_, max_displacement_t_);
}

double HoltropMennenPropulsionFactors::WakeFraction(double ship_speed_mps,
                                                    double displacement_t) const {
  Check(ship_speed_mps, displacement_t);
  return wake_.Evaluate(std::abs(ship_speed_mps), displacement_t);
}

double HoltropMennenPropulsionFactors::ThrustDeduction(double ship_speed_mps,
                                                       double displacement_t) const {
  Check(ship_speed_mps, displacement_t);
  return thrust_deduction_.Evaluate(std::abs(ship_speed_mps), displacement_t);
}

}  // namespace propsense::plant
