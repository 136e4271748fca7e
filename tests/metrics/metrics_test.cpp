#include "metrics/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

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

TEST(Spl, EquationFourAveragesTheTermsOverAllTrials) {
  // Terms: 3/3 = 1, 3/6 = 0.5, failure 0, 4/5 = 0.8, shorter than minimal 1; sum 3.3 over 5.
  const std::vector<SplInput> trials = {
      {true, 3, 3}, {true, 3, 6}, {false, 4, 4}, {true, 4, 5}, {true, 5, 2}};
  EXPECT_DOUBLE_EQ(spl(trials), 3.3 / 5);
}

TEST(Spl, RejectsNoTrials) { EXPECT_THROW(spl({}), std::invalid_argument); }

TEST(SuccessRate, IsSuccessesOverTrials) {
  EXPECT_DOUBLE_EQ(success_rate(14, 15), 14.0 / 15);
  EXPECT_THROW(success_rate(0, 0), std::invalid_argument);
  EXPECT_THROW(success_rate(3, 2), std::invalid_argument);
}

TEST(Mean, IsTheArithmeticMean) {
  const std::vector<double> v = {21.0, 25.0, 32.0};
  EXPECT_DOUBLE_EQ(mean(v), 26.0);
  EXPECT_THROW(mean({}), std::invalid_argument);
}

TEST(WilsonInterval, NoSuccessesHasLowerBoundZero) {
  // p = 0: the upper bound is z^2 / (n + z^2) = 3.84146 / 13.84146.
  Interval i = wilson_interval(0, 10);
  EXPECT_DOUBLE_EQ(i.lower, 0.0);
  EXPECT_NEAR(i.upper, 0.277533, 1e-6);
}

TEST(WilsonInterval, MatchesTheFormulaForATableCell) {
  // 42 of 45: centre (0.93333 + 1.92073 / 45) / (1 + 3.84146 / 45) = 0.899251,
  // half 1.95996 * sqrt(0.93333 * 0.06667 / 45 + 3.84146 / 8100) / 1.085366 = 0.077817.
  Interval i = wilson_interval(42, 45);
  EXPECT_NEAR(i.lower, 0.821434, 1e-6);
  EXPECT_NEAR(i.upper, 0.977068, 1e-6);
}

TEST(Bootstrap, ConstantValuesGiveAPointInterval) {
  const std::vector<double> v(20, 0.75);
  Interval i = bootstrap_mean_interval(v);
  EXPECT_DOUBLE_EQ(i.lower, 0.75);
  EXPECT_DOUBLE_EQ(i.upper, 0.75);
}

TEST(Bootstrap, IsDeterministicForASeedAndCoversTheMean) {
  std::vector<double> v;
  for (int i = 0; i < 100; ++i) v.push_back(i % 2 == 0 ? 1.0 : 0.0);
  const Interval a = bootstrap_mean_interval(v);
  const Interval b = bootstrap_mean_interval(v);
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  // The normal approximation is 0.5 +- 1.96 * 0.05 = [0.402, 0.598].
  EXPECT_GT(a.lower, 0.37);
  EXPECT_LT(a.lower, 0.43);
  EXPECT_GT(a.upper, 0.57);
  EXPECT_LT(a.upper, 0.63);
  // Another seed draws other resamples (values off any lattice, so that the means differ).
  std::vector<double> w;
  for (int i = 0; i < 50; ++i) w.push_back(std::sqrt(static_cast<double>(i)));
  BootstrapOptions other;
  other.seed = 7;
  const Interval c = bootstrap_mean_interval(w);
  const Interval d = bootstrap_mean_interval(w, other);
  EXPECT_TRUE(c.lower != d.lower || c.upper != d.upper);
}

TEST(Bootstrap, OneResampleGivesItsMeanAsBothBounds) {
  const std::vector<double> v = {2.0};
  BootstrapOptions one;
  one.resamples = 1;
  Interval i = bootstrap_mean_interval(v, one);
  EXPECT_DOUBLE_EQ(i.lower, 2.0);
  EXPECT_DOUBLE_EQ(i.upper, 2.0);
}

TEST(Bootstrap, SeveralSeriesInOnePassGiveTheIntervalsOfOneCallEach) {
  // Off any lattice, so that other draws would give other bounds; one series constant, one with
  // signed zeros among equal values.
  for (const std::size_t n : {1u, 2u, 7u, 60u, 333u}) {
    std::vector<double> a, b, c(n, 0.8125), d;
    for (std::size_t i = 0; i < n; ++i) {
      a.push_back(std::sqrt(static_cast<double>(i) + 0.5));
      b.push_back(std::sin(static_cast<double>(i) * 1.7) * 40.0 + 3.0);
      d.push_back(i % 3 == 0 ? -0.0 : 0.0);
    }
    for (const std::uint64_t seed : {20240ull, 7ull}) {
      BootstrapOptions options;
      options.seed = seed;
      const std::span<const double> series[] = {a, b, c, d};
      const std::vector<Interval> joint = bootstrap_mean_intervals(series, options);
      ASSERT_EQ(joint.size(), 4u);
      for (std::size_t k = 0; k < 4; ++k) {
        const Interval alone = bootstrap_mean_interval(series[k], options);
        EXPECT_EQ(joint[k].lower, alone.lower) << n << " " << k;
        EXPECT_EQ(joint[k].upper, alone.upper) << n << " " << k;
      }
    }
  }
  // The bounds of a and b as the single-series bootstrap gave them before the joint pass.
  const double before[][4] = {
      {0.70710678118654757, 0.70710678118654757, 3, 3},
      {0.70710678118654757, 1.2247448713915889, 3, 42.666592418098745},
      {1.3067428273743629, 2.1796157819162532, -14.392297669501197, 25.555169409251413},
      {4.7082999173524662, 5.6337824920863433, -4.0399401035191804, 9.8397051641563102},
      {11.692335033657331, 12.622463055592641, -0.050876345358600743, 6.072894501715222}};
  std::size_t row = 0;
  for (const std::size_t n : {1u, 2u, 7u, 60u, 333u}) {
    std::vector<double> a, b;
    for (std::size_t i = 0; i < n; ++i) {
      a.push_back(std::sqrt(static_cast<double>(i) + 0.5));
      b.push_back(std::sin(static_cast<double>(i) * 1.7) * 40.0 + 3.0);
    }
    const std::span<const double> series[] = {a, b};
    const std::vector<Interval> joint = bootstrap_mean_intervals(series);
    EXPECT_EQ(joint[0].lower, before[row][0]) << n;
    EXPECT_EQ(joint[0].upper, before[row][1]) << n;
    EXPECT_EQ(joint[1].lower, before[row][2]) << n;
    EXPECT_EQ(joint[1].upper, before[row][3]) << n;
    ++row;
  }
  // A constant series' interval is what 2000 drawn resamples give: its mean.
  const std::vector<double> c(60, 0.1);
  double sum = 0;
  for (double v : c) sum += v;
  const Interval point = bootstrap_mean_interval(c);
  EXPECT_EQ(point.lower, sum / 60);
  EXPECT_EQ(point.upper, sum / 60);
  const std::vector<double> shorter(59, 0.1);
  const std::span<const double> unequal[] = {c, shorter};
  EXPECT_THROW(bootstrap_mean_intervals(unequal), std::invalid_argument);
  EXPECT_THROW(bootstrap_mean_intervals({}), std::invalid_argument);
}

TEST(Bootstrap, RejectsBadInput) {
  EXPECT_THROW(bootstrap_mean_interval({}), std::invalid_argument);
  const std::vector<double> v = {1.0};
  BootstrapOptions bad;
  bad.confidence = 1.0;
  EXPECT_THROW(bootstrap_mean_interval(v, bad), std::invalid_argument);
  bad = {};
  bad.resamples = 0;
  EXPECT_THROW(bootstrap_mean_interval(v, bad), std::invalid_argument);
}

}  // namespace
}  // namespace lipbench
