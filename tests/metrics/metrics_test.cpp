#include "metrics/metrics.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace lipbench {
namespace {

TEST(SplTerm, SuccessAtMinimalStepsIsOne) { EXPECT_DOUBLE_EQ(spl_term(true, 4, 4), 1.0); }

TEST(SplTerm, LongerPlansAreWeightedByMinimalOverTaken) {
  EXPECT_DOUBLE_EQ(spl_term(true, 3, 6), 0.5);
  EXPECT_DOUBLE_EQ(spl_term(true, 4, 5), 0.8);
}

TEST(SplTerm, ShorterThanMinimalIsCappedAtOne) { EXPECT_DOUBLE_EQ(spl_term(true, 4, 2), 1.0); }

TEST(SplTerm, FailureIsZero) { EXPECT_DOUBLE_EQ(spl_term(false, 4, 4), 0.0); }

TEST(SplTerm, RejectsNonPositiveMinimalSteps) {
  EXPECT_THROW(spl_term(true, 0, 3), std::invalid_argument);
}

TEST(WilsonInterval, MatchesHandComputedValues) {
  // 8 of 10 at 95 %: centre (0.8 + 1.9208/10) / 1.38415 = 0.71672, half 0.22641.
  Interval i = wilson_interval(8, 10);
  EXPECT_NEAR(i.lower, 0.4902, 1e-4);
  EXPECT_NEAR(i.upper, 0.9433, 1e-4);
}

TEST(WilsonInterval, AllSuccessesHasUpperBoundOne) {
  Interval i = wilson_interval(15, 15);
  EXPECT_DOUBLE_EQ(i.upper, 1.0);
  EXPECT_NEAR(i.lower, 0.7961, 1e-4);
}

TEST(WilsonInterval, NoTrialsIsTheWholeRange) {
  Interval i = wilson_interval(0, 0);
  EXPECT_EQ(i.lower, 0.0);
  EXPECT_EQ(i.upper, 1.0);
}

TEST(WilsonInterval, RejectsMoreSuccessesThanTrials) {
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
}

}  // namespace
}  // namespace lipbench
