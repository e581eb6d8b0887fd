// The progress line's ETA: at the rate so far, and no later than a time limit (--minutes).
#include "trainer/progress.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ptn::test {
namespace {

TEST(Progress, EtaIsTheRateOrTheTimeLimitWhicheverComesFirst) {
  // 100 of 1000 steps in 10 s: 90 s more at that rate.
  EXPECT_DOUBLE_EQ(Progress::eta_seconds(100, 1000, 10.0), 90.0);
  // An 8-minute limit after 10 s: 470 s left, later than the rate's 90 s.
  EXPECT_DOUBLE_EQ(Progress::eta_seconds(100, 1000, 10.0, 480.0), 90.0);
  // 100 of 200000 steps: the rate says hours, the limit 470 s.
  EXPECT_DOUBLE_EQ(Progress::eta_seconds(100, 200000, 10.0, 480.0), 470.0);
  EXPECT_DOUBLE_EQ(Progress::eta_seconds(100, 200000, 500.0, 480.0), 0.0);
  // Nothing done yet: unknown, or the time limit.
  EXPECT_TRUE(std::isnan(Progress::eta_seconds(0, 1000, 1.0)));
  EXPECT_DOUBLE_EQ(Progress::eta_seconds(0, 1000, 1.0, 60.0), 59.0);
}

}  // namespace
}  // namespace ptn::test
