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
  const std::span<const double> one[] = {values};
  return bootstrap_mean_intervals(one, options).front();
}

std::vector<Interval> bootstrap_mean_intervals(std::span<const std::span<const double>> series,
                                               const BootstrapOptions& options) {
  if (series.empty() || series.front().empty()) {
    throw std::invalid_argument("bootstrap_mean_interval: no values");
  }
  const std::size_t n = series.front().size();
  for (const auto& values : series) {
    if (values.size() != n) {
      throw std::invalid_argument("bootstrap_mean_intervals: series of different lengths");
    }
  }
  if (options.resamples < 1) {
    throw std::invalid_argument("bootstrap_mean_interval: resamples must be at least 1");
  }
  if (!(options.confidence > 0 && options.confidence < 1)) {
    throw std::invalid_argument("bootstrap_mean_interval: confidence must be in (0, 1)");
  }
  const auto resamples = static_cast<std::size_t>(options.resamples);
  const double tail = (1 - options.confidence) / 2;
  std::vector<Interval> intervals(series.size());
  // A series of equal finite values has one mean for every resample: its n equal terms added in the
  // same order (any mix of +0 and -0 sums to +0), and the quantiles of equal means are that mean.
  std::vector<std::size_t> drawn;  // the series whose resamples are drawn
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& values = series[k];
    const bool constant =
        std::isfinite(values.front()) &&
        std::all_of(values.begin(), values.end(), [&](double v) { return v == values.front(); });
    if (!constant) {
      drawn.push_back(k);
      continue;
    }
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += values[i];
    const double m = sum / static_cast<double>(n);
    intervals[k] = {m, m};
  }
  if (drawn.empty()) return intervals;
  SplitMix64 rng(options.seed);
  const std::uint64_t limit = SplitMix64::rejection_limit(n);
  // means[j * resamples + r]: resample r of the j-th drawn series; every series sums the values
  // at the same drawn indexes, in the same order, as a call for it alone would.
  std::vector<double> means(drawn.size() * resamples);
  const double count = static_cast<double>(n);
  if (drawn.size() <= 2) {
    // One or two series (a cell's SPL and process time), summed in registers.
    const double* a = series[drawn[0]].data();
    const double* b = drawn.size() == 2 ? series[drawn[1]].data() : nullptr;
    for (std::size_t r = 0; r < resamples; ++r) {
      double sum_a = 0, sum_b = 0;
      if (b) {
        for (std::size_t i = 0; i < n; ++i) {
          const std::uint64_t at = rng.below(n, limit);
          sum_a += a[at];
          sum_b += b[at];
        }
        means[resamples + r] = sum_b / count;
      } else {
        for (std::size_t i = 0; i < n; ++i) sum_a += a[rng.below(n, limit)];
      }
      means[r] = sum_a / count;
    }
  } else {
    std::vector<double> sums(drawn.size());
    for (std::size_t r = 0; r < resamples; ++r) {
      std::fill(sums.begin(), sums.end(), 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t at = rng.below(n, limit);
        for (std::size_t j = 0; j < drawn.size(); ++j) sums[j] += series[drawn[j]][at];
      }
      for (std::size_t j = 0; j < drawn.size(); ++j) means[j * resamples + r] = sums[j] / count;
    }
  }
  for (std::size_t j = 0; j < drawn.size(); ++j) {
    std::vector<double> sorted(means.begin() + static_cast<std::ptrdiff_t>(j * resamples),
                               means.begin() + static_cast<std::ptrdiff_t>((j + 1) * resamples));
    std::sort(sorted.begin(), sorted.end());
    intervals[drawn[j]] = {quantile(sorted, tail), quantile(sorted, 1 - tail)};
  }
  return intervals;
}

}  // namespace lipbench
