#include "propsense/plant/units.h"

#include <gtest/gtest.h>

namespace propsense::plant {
namespace {

TEST(Units, KnotIsExactlyOneNauticalMilePerHour) {
  EXPECT_NEAR(KnotsToMetresPerSecond(25.0), 12.8611111111, 1e-9);  // HM 1982 example speed
  EXPECT_NEAR(MetresPerSecondToKnots(KnotsToMetresPerSecond(17.3)), 17.3, 1e-12);
}

TEST(Units, AnglesAndSpeedsRoundTrip) {
  EXPECT_DOUBLE_EQ(RadiansToDegrees(DegreesToRadians(24.45)), 24.45);
  EXPECT_DOUBLE_EQ(RpmToRps(120.0), 2.0);
  EXPECT_DOUBLE_EQ(RpsToRpm(2.0), 120.0);
}

}  // namespace
}  // namespace propsense::plant
