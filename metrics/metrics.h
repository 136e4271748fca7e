#pragma once
// Pure metric functions over trial outcomes (paper §IV-C): the SPL term of equation (4) and
// Wilson score intervals for success rates.

#include <cstddef>

namespace lipbench {

/// One trial's term of equation (4): S_i * l_i / max(p_i, l_i). `min_steps` (l_i) must be
/// positive and `steps` (p_i) non-negative; throws std::invalid_argument otherwise. 0 on failure.
double spl_term(bool success, int min_steps, int steps);

/// A closed interval [lower, upper] within [0, 1].
struct Interval {
  double lower = 0;
  double upper = 0;
};

/// Wilson score interval for `successes` out of `trials` at the normal quantile `z` (1.959964 for
/// 95 %). For zero trials the interval is [0, 1]. Throws std::invalid_argument when
/// successes > trials.
Interval wilson_interval(std::size_t successes, std::size_t trials, double z = 1.959963984540054);

}  // namespace lipbench
