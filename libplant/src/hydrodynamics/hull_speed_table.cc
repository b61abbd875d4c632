#include "propsense/plant/hydrodynamics/hull_speed_table.h"

#include <algorithm>
#include <cmath>

#include "propsense/train/error.h"

namespace propsense::plant {

HullSpeedTable::HullSpeedTable(std::shared_ptr<const ResistanceModel> resistance,
                               std::shared_ptr<const PropulsionFactors> factors,
                               double displacement_t, double max_speed_mps,
                               double speed_step_mps)
    : resistance_(std::move(resistance)),
      factors_(std::move(factors)),
      displacement_t_(displacement_t),
      step_(speed_step_mps),
      max_speed_(max_speed_mps) {
  if (!resistance_ || !factors_) throw InputError("hull speed table: model missing");
  if (!(speed_step_mps > 0.0) || !(max_speed_mps > speed_step_mps)) {
    throw InputError("hull speed table: need 0 < speed_step_mps < max_speed_mps");
  }
  inverse_step_ = 1.0 / step_;
  const std::size_t count = static_cast<std::size_t>(std::floor(max_speed_ * inverse_step_)) + 1;
  max_speed_ = static_cast<double>(count - 1) * step_;
  nodes_.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double u = static_cast<double>(i) * step_;
    nodes_.push_back({resistance_->Resistance(u, displacement_t_),
                      factors_->WakeFraction(u, displacement_t_),
                      factors_->ThrustDeduction(u, displacement_t_)});
  }
}

double HullSpeedTable::MaxRelativeError() const {
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < nodes_.size(); ++i) {
    const double u = (static_cast<double>(i) + 0.5) * step_;
    if (u < 0.5) continue;
    auto rel = [](double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-12); };
    worst = std::max(
        {worst, rel(Resistance(u, displacement_t_), resistance_->Resistance(u, displacement_t_)),
         rel(WakeFraction(u, displacement_t_), factors_->WakeFraction(u, displacement_t_)),
         rel(ThrustDeduction(u, displacement_t_), factors_->ThrustDeduction(u, displacement_t_))});
  }
  return worst;
}

bool HullSpeedTable::Locate(double speed_abs, std::size_t* index, double* fraction) const {
  if (!(speed_abs < max_speed_)) return false;
  const double position = speed_abs * inverse_step_;
  const double floor = std::floor(position);
  *index = static_cast<std::size_t>(floor);
  *fraction = position - floor;
  return true;
}

double HullSpeedTable::Resistance(double ship_speed_mps, double displacement_t) const {
  std::size_t i;
  double f;
  if (displacement_t != displacement_t_ || !Locate(std::abs(ship_speed_mps), &i, &f) ||
      ship_speed_mps < 0.0) {
    return resistance_->Resistance(ship_speed_mps, displacement_t);
  }
  return nodes_[i].resistance_n + f * (nodes_[i + 1].resistance_n - nodes_[i].resistance_n);
}

double HullSpeedTable::WakeFraction(double ship_speed_mps, double displacement_t) const {
  std::size_t i;
  double f;
  if (displacement_t != displacement_t_ || !Locate(std::abs(ship_speed_mps), &i, &f) ||
      ship_speed_mps < 0.0) {
    return factors_->WakeFraction(ship_speed_mps, displacement_t);
  }
  return nodes_[i].wake_fraction + f * (nodes_[i + 1].wake_fraction - nodes_[i].wake_fraction);
}

double HullSpeedTable::ThrustDeduction(double ship_speed_mps, double displacement_t) const {
  std::size_t i;
  double f;
  if (displacement_t != displacement_t_ || !Locate(std::abs(ship_speed_mps), &i, &f) ||
      ship_speed_mps < 0.0) {
    return factors_->ThrustDeduction(ship_speed_mps, displacement_t);
  }
  return nodes_[i].thrust_deduction +
         f * (nodes_[i + 1].thrust_deduction - nodes_[i].thrust_deduction);
}

}  // namespace propsense::plant
