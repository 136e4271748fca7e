#include "util/durations.h"

#include <gtest/gtest.h>

#include <limits>

namespace lipbench {
namespace {

TEST(FormatSeconds, WholeSecondsHaveNoDecimalsAndFractionsNoTrailingZeros) {
  EXPECT_EQ(format_seconds(1.0), "1 s");
  EXPECT_EQ(format_seconds(120.0), "120 s");
  EXPECT_EQ(format_seconds(0.25), "0.25 s");
  EXPECT_EQ(format_seconds(117.2345, 2), "117.23 s");
  EXPECT_EQ(format_seconds(-560.0), "-560 s");
  EXPECT_EQ(format_seconds(0.0004), "0 s");
  EXPECT_EQ(format_seconds(-0.0001), "0 s");
  EXPECT_EQ(format_seconds(2.5, 0), "2 s");  // printf rounding: half to even
}

TEST(FormatSeconds, ValuesThatAreNotFiniteAreNamed) {
  EXPECT_EQ(format_seconds(std::numeric_limits<double>::infinity()), "inf s");
  EXPECT_EQ(format_seconds(-std::numeric_limits<double>::infinity()), "-inf s");
  EXPECT_EQ(format_seconds(std::numeric_limits<double>::quiet_NaN()), "nan s");
  EXPECT_EQ(format_seconds(1e300).size(), 301u + 2u);
}

}  // namespace
}  // namespace lipbench
