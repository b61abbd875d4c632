#pragma once
// Per-run speed table of a hull: the resistance R(u) and the propulsion factors w(u), t(u) of
// any ResistanceModel / PropulsionFactors sampled at ONE displacement (a run's loading
// condition is constant) on a fine uniform speed grid, so the simulator's right-hand side does
// one cheap linear interpolation instead of three general model evaluations. At any other
// displacement, at negative speed or beyond the grid, it forwards to the wrapped models (exact behaviour).
// Interpolation error is stated by MaxRelativeError() and tested against the wrapped models
// (ferry, 0.005 m/s spacing: about 2e-5 relative for u >= 0.5 m/s).
#include <memory>
#include <vector>

#include "propsense/plant/hydrodynamics/hull.h"

namespace propsense::plant {

// R, w and t at one speed and displacement.
struct HullTerms {
  double resistance_n = 0.0;
  double wake_fraction = 0.0;
  double thrust_deduction = 0.0;
};

class HullSpeedTable final : public ResistanceModel, public PropulsionFactors {
 public:
  // Samples the models at displacement_t on [0, max_speed_mps] with spacing speed_step_mps.
  // Throws InputError for null models or non-positive range / step.
  HullSpeedTable(std::shared_ptr<const ResistanceModel> resistance,
                 std::shared_ptr<const PropulsionFactors> factors, double displacement_t,
                 double max_speed_mps, double speed_step_mps);

  double Resistance(double ship_speed_mps, double displacement_t) const override;
  double WakeFraction(double ship_speed_mps, double displacement_t) const override;
  double ThrustDeduction(double ship_speed_mps, double displacement_t) const override;

  // All three in one lookup; false (terms untouched) when the point is not tabulated (other
  // displacement, negative speed, beyond the grid) so the caller asks the models instead.
  bool Lookup(double ship_speed_mps, double displacement_t, HullTerms* terms) const {
    if (displacement_t != displacement_t_ || !(ship_speed_mps >= 0.0) ||
        !(ship_speed_mps < max_speed_)) {
      return false;
    }
    const double position = ship_speed_mps * inverse_step_;
    const std::size_t i = static_cast<std::size_t>(position);
    const double f = position - static_cast<double>(i);
    const Node& a = nodes_[i];
    const Node& b = nodes_[i + 1];
    terms->resistance_n = a.resistance_n + f * (b.resistance_n - a.resistance_n);
    terms->wake_fraction = a.wake_fraction + f * (b.wake_fraction - a.wake_fraction);
    terms->thrust_deduction = a.thrust_deduction + f * (b.thrust_deduction - a.thrust_deduction);
    return true;
  }

  double displacement_t() const { return displacement_t_; }
  // Largest relative difference to the wrapped models at the midpoints between nodes with
  // u >= 0.5 m/s (resistance, wake and thrust deduction together). Computed on each call, not
  // at construction: it costs as much as building the table, and a run never needs it.
  double MaxRelativeError() const;

 private:
  struct Node {
    double resistance_n, wake_fraction, thrust_deduction;
  };
  // Index and fraction for |u|; false when outside the grid.
  bool Locate(double speed_abs, std::size_t* index, double* fraction) const;
  std::shared_ptr<const ResistanceModel> resistance_;
  std::shared_ptr<const PropulsionFactors> factors_;
  double displacement_t_ = 0.0;
  double step_ = 0.0, inverse_step_ = 0.0, max_speed_ = 0.0;
  std::vector<Node> nodes_;
};

}  // namespace propsense::plant
