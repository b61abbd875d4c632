#include "propsense/train/progress.h"

#include <gtest/gtest.h>

#include <sstream>

namespace propsense::train {
namespace {

TEST(FormatProgress, ShowsEpochPerformanceValidationAndEta) {
  EpochRecord r;
  r.epoch = 10;
  r.time_s = 2.0;
  r.cost = 0.00123;
  r.validation_cost = 0.5;
  r.validation_failures = 2;
  // 0.2 s per epoch, 90 epochs left -> 18 s.
  EXPECT_EQ(FormatProgress(1, 3, 100, r),
            "restart 2/3  epoch 10/100  perf 1.230e-03  val 5.000e-01 (fail 2)  ETA <= 18 s");
  r.validation_cost = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(FormatProgress(0, 1, 100, r), "epoch 10/100  perf 1.230e-03  ETA <= 18 s");
}

TEST(ProgressLine, PrintsNothingWhenDisabled) {
  std::ostringstream out;
  ProgressLine line(&out, false, 100, 1);
  EpochRecord r;
  EXPECT_TRUE(line.Update(0, r));
  line.Finish();
  EXPECT_TRUE(out.str().empty());
}

TEST(ProgressLine, RedrawsInPlaceAndEndsWithANewline) {
  std::ostringstream out;
  ProgressLine line(&out, true, 5, 1, 0.0);
  EpochRecord r;
  for (int e = 0; e <= 2; ++e) {
    r.epoch = e;
    r.time_s = e;
    line.Update(0, r);
  }
  line.Finish();
  const std::string s = out.str();
  EXPECT_EQ(std::count(s.begin(), s.end(), '\r'), 3);
  EXPECT_EQ(s.back(), '\n');
  EXPECT_NE(s.find("epoch 2/5"), std::string::npos);
}

}  // namespace
}  // namespace propsense::train
