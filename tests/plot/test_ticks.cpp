#include "cablelash/plot/ticks.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace cablelash::plot;

namespace {
std::vector<std::string> labels(const std::vector<Tick>& ticks) {
  std::vector<std::string> out;
  for (const auto& t : ticks)
    if (!t.label.empty()) out.push_back(t.label);
  return out;
}
}  // namespace

TEST(Ticks, StepsAreOneTwoTwoPointFiveOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_step(0, 1, 5), 0.2);
  EXPECT_DOUBLE_EQ(nice_step(0, 1, 10), 0.1);
  EXPECT_DOUBLE_EQ(nice_step(0, 10, 4), 2.5);
  EXPECT_DOUBLE_EQ(nice_step(0, 37, 6), 5.0);  // 6.17: nearer 5 than 10
  EXPECT_DOUBLE_EQ(nice_step(0, 0.003, 3), 0.001);
}

TEST(Ticks, LabelsHaveTheDecimalsOfTheStepAndNoBinaryNoise) {
  // 3 * 0.1 is 0.30000000000000004 in binary; the label is "0.3".
  EXPECT_EQ(labels(linear_ticks(0.0, 1.0, 10)),
            (std::vector<std::string>{"0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1.0"}));
  EXPECT_EQ(labels(linear_ticks(-0.31, 0.31, 6)), (std::vector<std::string>{"-0.3", "-0.2", "-0.1", "0.0", "0.1", "0.2", "0.3"}));
  EXPECT_EQ(labels(linear_ticks(0, 10, 4)), (std::vector<std::string>{"0.0", "2.5", "5.0", "7.5", "10.0"}));
  EXPECT_EQ(tick_label(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(tick_label(-1e-17, 0.1), "0.0");  // never "-0.0"
  EXPECT_EQ(tick_label(1.5e-6, 5e-7), "1.5e-06");
  EXPECT_EQ(tick_label(2e7, 5e6), "2e+07");
}

TEST(Ticks, TicksLieInsideTheRange) {
  for (const auto& t : linear_ticks(1.95, 2.07, 5)) {
    EXPECT_GE(t.value, 1.95);
    EXPECT_LE(t.value, 2.07);
  }
  EXPECT_EQ(labels(linear_ticks(1.95, 2.07, 5)), (std::vector<std::string>{"1.950", "1.975", "2.000", "2.025", "2.050"}));
}

TEST(Ticks, LogAxesHaveDecadesAndTwoAndFiveOnShortRanges) {
  EXPECT_EQ(labels(log_ticks(0.01, 1000)), (std::vector<std::string>{"0.01", "0.1", "1", "10", "100", "1000"}));
  EXPECT_EQ(labels(log_ticks(10, 200)), (std::vector<std::string>{"10", "20", "50", "100", "200"}));
  const auto all = log_ticks(1, 100);
  EXPECT_EQ(all.size(), 19u);  // 1..9, 10..90, 100
}

TEST(Ticks, RangesForConstantsEmptyDataAndPadding) {
  const Range c = auto_range(5, 5, false, 0.04);
  EXPECT_DOUBLE_EQ(c.lo, 4.5);
  EXPECT_DOUBLE_EQ(c.hi, 5.5);
  const Range z = auto_range(0, 0, false, 0.04);
  EXPECT_DOUBLE_EQ(z.lo, -1);
  EXPECT_DOUBLE_EQ(z.hi, 1);
  const Range none = auto_range(1, 0, false, 0.04);
  EXPECT_DOUBLE_EQ(none.lo, 0);
  EXPECT_DOUBLE_EQ(none.hi, 1);
  const Range p = auto_range(0, 10, false, 0.05);
  EXPECT_DOUBLE_EQ(p.lo, -0.5);
  EXPECT_DOUBLE_EQ(p.hi, 10.5);
  const Range l = auto_range(10, 10, true, 0.04);
  EXPECT_NEAR(l.lo, std::pow(10.0, 0.5), 1e-12);
  EXPECT_NEAR(l.hi, std::pow(10.0, 1.5), 1e-12);
}
