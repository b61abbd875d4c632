#include "propsense/plant/schedule.h"

#include <gtest/gtest.h>

namespace propsense::plant {
namespace {

TEST(PiecewiseLinear, InterpolatesAndHoldsBeyondTheEnds) {
  const PiecewiseLinear f{{0.0, 1.0, 3.0}, {1.0, 3.0, 2.0}};
  ASSERT_TRUE(f.IsValid(nullptr));
  EXPECT_DOUBLE_EQ(f.Evaluate(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(f.Evaluate(0.5), 2.0);
  EXPECT_DOUBLE_EQ(f.Evaluate(2.0), 2.5);
  EXPECT_DOUBLE_EQ(f.Evaluate(5.0), 2.0);
}

TEST(PiecewiseLinear, RejectsUnsortedPoints) {
  const PiecewiseLinear f{{0.0, 0.0}, {1.0, 2.0}};
  std::string error;
  EXPECT_FALSE(f.IsValid(&error));
  EXPECT_EQ(error, "x[1]: must be greater than the previous point");
}

TEST(TimeProfile, StepsAndRamps) {
  const TimeProfile p{0.5, {{10.0, 1.0, 0.0}, {20.0, 0.0, 10.0}}};
  ASSERT_TRUE(p.IsValid(nullptr));
  EXPECT_DOUBLE_EQ(p.Evaluate(0.0), 0.5);
  EXPECT_DOUBLE_EQ(p.Evaluate(9.99), 0.5);
  EXPECT_DOUBLE_EQ(p.Evaluate(10.0), 1.0);
  EXPECT_DOUBLE_EQ(p.Evaluate(25.0), 0.5);
  EXPECT_DOUBLE_EQ(p.Evaluate(40.0), 0.0);
}

TEST(TimeProfile, RejectsOverlappingEvents) {
  const TimeProfile p{0.0, {{10.0, 1.0, 20.0}, {20.0, 0.0, 0.0}}};
  std::string error;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("events[1].time_s"), std::string::npos);
}

}  // namespace
}  // namespace propsense::plant
