#pragma once
// Pure metric functions over trial outcomes (paper §IV-C): the SPL term of equation (4), the
// success rate and SPL over a set of trials, Wilson score intervals for success rates and
// percentile-bootstrap intervals for means (SPL, times).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace lipbench {

/// One trial's term of equation (4): S_i * l_i / max(p_i, l_i). `min_steps` (l_i) must be
/// positive and `steps` (p_i) non-negative; throws std::invalid_argument otherwise. 0 on failure.
double spl_term(bool success, int min_steps, int steps);

/// The inputs of one trial to equation (4).
struct SplInput {
  bool success = false;  ///< S_i
  int min_steps = 1;     ///< l_i, positive
  int steps = 0;         ///< p_i, non-negative
};

/// Equation (4): (1/N) * sum_i S_i * l_i / max(p_i, l_i). Throws std::invalid_argument for no
/// trials or an invalid term (see spl_term).
double spl(std::span<const SplInput> trials);

/// Successes divided by trials; throws std::invalid_argument for zero trials or
/// successes > trials.
double success_rate(std::size_t successes, std::size_t trials);

/// The arithmetic mean; throws std::invalid_argument for no values.
double mean(std::span<const double> values);

/// A closed interval [lower, upper].
struct Interval {
  double lower = 0;
  double upper = 0;
};

/// Wilson score interval for `successes` out of `trials` at the normal quantile `z` (1.959964 for
/// 95 %). For zero trials the interval is [0, 1]. Throws std::invalid_argument when
/// successes > trials.
Interval wilson_interval(std::size_t successes, std::size_t trials, double z = 1.959963984540054);

/// Settings of bootstrap_mean_interval.
struct BootstrapOptions {
  int resamples = 2000;        ///< number of resamples, >= 1
  double confidence = 0.95;    ///< in (0, 1)
  std::uint64_t seed = 20240;  ///< the resampling is deterministic for a given seed and input
};

/// Percentile-bootstrap interval of the mean of `values`: the mean of `resamples` resamples drawn
/// with replacement, cut at the (1 - confidence) / 2 and (1 + confidence) / 2 quantiles (type 7
/// interpolation). The same values in the same order and seed give the same interval on every
/// platform (SplitMix64 and an unbiased bounded draw, not <random>'s distributions). Throws
/// std::invalid_argument for no values or out-of-range options.
Interval bootstrap_mean_interval(std::span<const double> values,
                                 const BootstrapOptions& options = {});

/// bootstrap_mean_interval of each series, all of one length, in one pass: each resample's indexes
/// are drawn once and serve every series (the intervals are those of one call per series). A
/// series of equal values gives its mean as both bounds without drawing. Throws
/// std::invalid_argument for no series, no values, series of different lengths or out-of-range
/// options.
std::vector<Interval> bootstrap_mean_intervals(std::span<const std::span<const double>> series,
                                               const BootstrapOptions& options = {});

}  // namespace lipbench
