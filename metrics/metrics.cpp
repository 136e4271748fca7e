#include "metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace lipbench {

namespace {

/// SplitMix64 (Steele, Lea and Flood 2014): small, fast and the same everywhere.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// The end of the last whole block of `bound` values below 2^64, for below().
  static std::uint64_t rejection_limit(std::uint64_t bound) {
    return UINT64_MAX - UINT64_MAX % bound;
  }
  /// A uniform draw from [0, bound) without modulo bias (rejection of the short last block);
  /// `limit` is rejection_limit(bound).
  std::uint64_t below(std::uint64_t bound, std::uint64_t limit) {
    std::uint64_t x = next();
    while (x >= limit) x = next();
    return x % bound;
  }

 private:
  std::uint64_t state_;
};

/// The q-quantile of sorted values, linear interpolation between order statistics (type 7).
double quantile(const std::vector<double>& sorted, double q) {
  const double h = (static_cast<double>(sorted.size()) - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

double spl_term(bool success, int min_steps, int steps) {
  if (min_steps <= 0) throw std::invalid_argument("spl_term: minimal steps must be positive");
  if (steps < 0) throw std::invalid_argument("spl_term: steps must be non-negative");
  if (!success) return 0.0;
  return static_cast<double>(min_steps) / static_cast<double>(std::max(steps, min_steps));
}

double spl(std::span<const SplInput> trials) {
  if (trials.empty()) throw std::invalid_argument("spl: no trials");
  double sum = 0;
  for (const SplInput& t : trials) sum += spl_term(t.success, t.min_steps, t.steps);
  return sum / static_cast<double>(trials.size());
}

double success_rate(std::size_t successes, std::size_t trials) {
  if (trials == 0) throw std::invalid_argument("success_rate: no trials");
  if (successes > trials) throw std::invalid_argument("success_rate: successes > trials");
  return static_cast<double>(successes) / static_cast<double>(trials);
}

double mean(std::span<const double> values) {
  if (values.empty()) throw std::invalid_argument("mean: no values");
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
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

Interval bootstrap_mean_interval(std::span<const double> values, const BootstrapOptions& options) {
  if (values.empty()) throw std::invalid_argument("bootstrap_mean_interval: no values");
  if (options.resamples < 1) {
    throw std::invalid_argument("bootstrap_mean_interval: resamples must be at least 1");
  }
  if (!(options.confidence > 0 && options.confidence < 1)) {
    throw std::invalid_argument("bootstrap_mean_interval: confidence must be in (0, 1)");
  }
  SplitMix64 rng(options.seed);
  const std::size_t n = values.size();
  const std::uint64_t limit = SplitMix64::rejection_limit(n);
  std::vector<double> means(static_cast<std::size_t>(options.resamples));
  for (double& m : means) {
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += values[rng.below(n, limit)];
    m = sum / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  const double tail = (1 - options.confidence) / 2;
  return {quantile(means, tail), quantile(means, 1 - tail)};
}

}  // namespace lipbench
