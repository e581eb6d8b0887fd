#include "trainer/export/ticks.h"

#include <gtest/gtest.h>

namespace ptn::out {
namespace {

std::vector<std::string> labels(const Ticks& t) {
  std::vector<std::string> out;
  for (double v : t.values) out.push_back(tick_label(v, t));
  return out;
}

TEST(Ticks, StepIsTheSmallestOneTwoFiveThatFits) {
  EXPECT_DOUBLE_EQ(nice_step(0, 1, 6), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(0, 1, 11), 0.1);
  EXPECT_DOUBLE_EQ(nice_step(0, 1, 10), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(0, 100, 6), 20);
  EXPECT_DOUBLE_EQ(nice_step(-3.7, 12.2, 8), 2);
  EXPECT_DOUBLE_EQ(nice_step(0, 345, 8), 50);
  EXPECT_DOUBLE_EQ(nice_step(0.001, 0.0047, 5), 0.001);
  EXPECT_DOUBLE_EQ(nice_step(0, 20000, 5), 5000);
  EXPECT_DOUBLE_EQ(nice_step(-1e308, 1e308, 5), 5e307);
}

TEST(Ticks, LinearTicksAndTheirLabels) {
  const Ticks a = linear_ticks(0, 1, 6);
  EXPECT_EQ(labels(a), (std::vector<std::string>{"0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
  EXPECT_EQ(labels(linear_ticks(-3.7, 12.2, 8)), (std::vector<std::string>{"-2", "0", "2", "4", "6", "8", "10", "12"}));
  EXPECT_EQ(labels(linear_ticks(-0.05, 0.1, 4)), (std::vector<std::string>{"-0.05", "0", "0.05", "0.10"}));
  EXPECT_EQ(labels(linear_ticks(0, 2e6, 5)), (std::vector<std::string>{"0", "5e5", "1.0e6", "1.5e6", "2.0e6"}));
  EXPECT_EQ(labels(linear_ticks(1e-4, 4e-4, 4)), (std::vector<std::string>{"1e-4", "2e-4", "3e-4", "4e-4"}));
  EXPECT_EQ(labels(linear_ticks(0, 25000, 6)),
            (std::vector<std::string>{"0", "5000", "10000", "15000", "20000", "25000"}));
}

TEST(Ticks, LogTicksAreDecadesOrOneTwoFive) {
  const Ticks d = log_ticks(1e-3, 10, 8);
  EXPECT_TRUE(d.log);
  EXPECT_EQ(labels(d), (std::vector<std::string>{"0.001", "0.01", "0.1", "1", "10"}));
  EXPECT_EQ(labels(log_ticks(1e-8, 1e4, 6)), (std::vector<std::string>{"1e-8", "1e-3", "1e2"}));
  EXPECT_EQ(labels(log_ticks(1e-6, 1e6, 7)),
            (std::vector<std::string>{"1e-6", "1e-4", "1e-2", "1e0", "1e2", "1e4", "1e6"}));
  EXPECT_EQ(labels(log_ticks(0.5, 1, 6)), (std::vector<std::string>{"0.5", "1"}));
  EXPECT_EQ(labels(log_ticks(0.05, 2.5, 7)), (std::vector<std::string>{"0.05", "0.1", "0.2", "0.5", "1", "2"}));
  EXPECT_EQ(labels(log_ticks(0.05, 2.5, 5)), (std::vector<std::string>{"0.1", "1"}));  // too many: decades
  EXPECT_EQ(labels(log_ticks(0.15, 0.6, 6)), (std::vector<std::string>{"0.2", "0.5"}));
  const Ticks lin = log_ticks(0.3, 0.45, 4);  // no 1-2-5 value inside: linear ticks
  EXPECT_FALSE(lin.log);
  EXPECT_EQ(labels(lin), (std::vector<std::string>{"0.30", "0.35", "0.40", "0.45"}));
}

TEST(Ticks, NoNegativeZero) {
  Ticks t;
  t.step = 0.1;
  t.values = {-0.0, 1e-18};
  EXPECT_EQ(tick_label(-0.0, t), "0");
  EXPECT_EQ(tick_label(1e-18, t), "0");
  EXPECT_EQ(tick_label(-0.1, t), "-0.1");
}

}  // namespace
}  // namespace ptn::out
