#include "propsense/plant/propulsion/faults.h"

#include <gtest/gtest.h>

#include <iterator>
#include <set>
#include <string>

#include "propsense/train/error.h"

namespace propsense::plant {
namespace {

FaultSpec Spec(FaultKind kind, double magnitude, FaultShape shape = FaultShape::kStep,
               double ramp = 0.0) {
  FaultSpec f;
  f.kind = kind;
  f.onset_s = 100.0;
  f.magnitude = magnitude;
  f.shape = shape;
  f.ramp_s = ramp;
  return f;
}

TEST(FaultSpec, StepIsAbruptAndRampIsIncipient) {
  const FaultSpec step = Spec(FaultKind::kPitchSensorOffset, 0.1);
  EXPECT_EQ(step.Activation(99.9), 0.0);
  EXPECT_EQ(step.Activation(100.0), 1.0);
  const FaultSpec ramp = Spec(FaultKind::kHydraulicLeak, -0.01, FaultShape::kRamp, 50.0);
  EXPECT_EQ(ramp.Activation(100.0), 0.0);
  EXPECT_DOUBLE_EQ(ramp.Activation(125.0), 0.5);
  EXPECT_EQ(ramp.Activation(200.0), 1.0);
}

TEST(FaultSpec, FaultClearsAtItsEnd) {
  FaultSpec f = Spec(FaultKind::kDieselGainChange, -0.2);
  f.end_s = 150.0;
  EXPECT_EQ(f.Activation(149.0), 1.0);
  EXPECT_EQ(f.Activation(150.0), 0.0);
}

TEST(FaultSchedule, PlantFaultsMapToTheirPlantValues) {
  const FaultSchedule s({Spec(FaultKind::kHydraulicLeak, -0.01),
                         Spec(FaultKind::kDieselGainChange, -0.2),
                         Spec(FaultKind::kAddedResistance, 0.15),
                         Spec(FaultKind::kPropellerThrustLoss, 0.1),
                         Spec(FaultKind::kPropellerTorqueRise, 0.05)});
  const PlantFaultValues before = s.PlantFaults(50.0);
  EXPECT_EQ(before.diesel_gain_change, 0.0);
  EXPECT_EQ(before.thrust_coefficient_factor, 1.0);
  const PlantFaultValues v = s.PlantFaults(120.0);
  EXPECT_DOUBLE_EQ(v.pitch_leak_rate_per_s, -0.01);
  EXPECT_DOUBLE_EQ(v.diesel_gain_change, -0.2);
  EXPECT_DOUBLE_EQ(v.added_resistance_fraction, 0.15);
  EXPECT_DOUBLE_EQ(v.thrust_coefficient_factor, 0.9);
  EXPECT_DOUBLE_EQ(v.torque_coefficient_factor, 1.05);
  EXPECT_EQ(s.ActiveFaults(120.0).size(), 5u);
  EXPECT_TRUE(s.ActiveFaults(50.0).empty());
}

TEST(FaultSchedule, SensorFaultsStayOutOfThePlant) {
  FaultSpec drift = Spec(FaultKind::kSensorDrift, 1000.0);
  drift.sensor = SensorId::kBrakePower;
  FaultSpec stuck = Spec(FaultKind::kSensorStuck, 0.0);
  stuck.sensor = SensorId::kShipSpeed;
  const FaultSchedule s({Spec(FaultKind::kPitchSensorOffset, 0.1),
                         Spec(FaultKind::kShaftSpeedSensorOffset, -0.05), drift, stuck});
  const PlantFaultValues p = s.PlantFaults(200.0);
  EXPECT_EQ(p.pitch_leak_rate_per_s, 0.0);
  EXPECT_EQ(p.diesel_gain_change, 0.0);
  const SensorFaultValues v = s.SensorFaults(200.0);
  EXPECT_DOUBLE_EQ(v.offset[static_cast<int>(SensorId::kPitchRatio)], 0.1);
  EXPECT_DOUBLE_EQ(v.offset[static_cast<int>(SensorId::kShaftSpeed)], -0.05);
  EXPECT_DOUBLE_EQ(v.offset[static_cast<int>(SensorId::kBrakePower)], 1000.0 * 100.0);
  EXPECT_TRUE(v.stuck[static_cast<int>(SensorId::kShipSpeed)]);
}

TEST(FaultSchedule, InvalidFaultIsRejectedWithItsIndex) {
  FaultSpec bad = Spec(FaultKind::kHydraulicLeak, -0.01, FaultShape::kRamp, 0.0);
  try {
    FaultSchedule s({Spec(FaultKind::kAddedResistance, 0.1), bad});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("faults[1].ramp_s"), std::string::npos);
  }
}

// Every kind (the enumeration's ten), each name distinct, back to its kind; an unknown name is
// refused.
TEST(FaultKind, EveryKindsNameRoundTrips) {
  const FaultKind kinds[] = {FaultKind::kPitchSensorOffset,   FaultKind::kHydraulicLeak,
                             FaultKind::kShaftSpeedSensorOffset, FaultKind::kDieselGainChange,
                             FaultKind::kAddedResistance,     FaultKind::kPropellerThrustLoss,
                             FaultKind::kPropellerTorqueRise, FaultKind::kSensorOffset,
                             FaultKind::kSensorDrift,         FaultKind::kSensorStuck};
  std::set<std::string> names;
  for (FaultKind k : kinds) {
    names.insert(ToString(k));
    FaultKind back = FaultKind::kPitchSensorOffset;
    ASSERT_TRUE(FromString(ToString(k), &back)) << ToString(k);
    EXPECT_EQ(back, k) << ToString(k);
  }
  EXPECT_EQ(names.size(), std::size(kinds));
  EXPECT_EQ(static_cast<int>(FaultKind::kSensorStuck) + 1, static_cast<int>(std::size(kinds)));
  FaultKind unused = FaultKind::kHydraulicLeak;
  EXPECT_FALSE(FromString("sensor_frozen", &unused));
}

}  // namespace
}  // namespace propsense::plant
