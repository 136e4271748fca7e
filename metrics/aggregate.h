#pragma once
// Aggregation of trial outcomes into the statistics of one table cell (a method on a group,
// constraint or level of one environment): success rate with its Wilson interval, SPL
// (equation (4)) with a bootstrap interval, process time over the successful trials (as the
// paper), and the makespan, LLM use, cache hit rate and failure kinds beside them.

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>

#include "metrics/metrics.h"
#include "metrics/outcome.h"

namespace lipbench {

/// Statistics of a set of trials.
struct CellStats {
  std::size_t trials = 0;
  std::size_t successes = 0;
  double success_rate = 0;
  Interval success_rate_ci;  ///< 95 % Wilson score interval
  double spl = 0;            ///< equation (4)
  Interval spl_ci;           ///< percentile bootstrap of the mean SPL term
  /// Mean process time of the successful trials, seconds; nullopt when none succeeded.
  std::optional<double> process_time_s;
  std::optional<Interval> process_time_ci;  ///< bootstrap, over the successful trials
  std::optional<double> llm_time_s;         ///< mean LLM part of process time, successful trials
  std::optional<double> makespan_s;         ///< mean makespan of the successful trials
  double llm_calls = 0;                     ///< mean per trial
  double tokens_in = 0;                     ///< mean per trial
  double tokens_out = 0;                    ///< mean per trial
  std::int64_t total_llm_calls = 0;
  std::int64_t total_cache_hits = 0;
  std::optional<double> cache_hit_rate;         ///< cache hits / LLM calls; nullopt without calls
  std::map<std::string, std::size_t> failures;  ///< failed trials by failure kind
  std::set<std::string> time_sources;           ///< the trials' llm_time_source values
};

/// Settings of aggregate().
struct AggregateOptions {
  double z = 1.959963984540054;  ///< normal quantile of the Wilson interval (95 %)
  BootstrapOptions bootstrap;
};

/// The statistics of `outcomes`, taken in the given order (the bootstrap depends on it; sort
/// first for results independent of the order trials finished in). Throws
/// std::invalid_argument for no outcomes.
CellStats aggregate(std::span<const TrialOutcome* const> outcomes,
                    const AggregateOptions& options = {});

}  // namespace lipbench
