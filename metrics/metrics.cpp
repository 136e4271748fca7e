#include "metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lipbench {

double spl_term(bool success, int min_steps, int steps) {
  if (min_steps <= 0) throw std::invalid_argument("spl_term: minimal steps must be positive");
  if (steps < 0) throw std::invalid_argument("spl_term: steps must be non-negative");
  if (!success) return 0.0;
  return static_cast<double>(min_steps) / static_cast<double>(std::max(steps, min_steps));
}

Interval wilson_interval(std::size_t successes, std::size_t trials, double z) {
  if (successes > trials) throw std::invalid_argument("wilson_interval: successes > trials");
  if (trials == 0) return {0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace lipbench
