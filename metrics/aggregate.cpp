#include "metrics/aggregate.h"

#include <stdexcept>
#include <vector>

namespace lipbench {

CellStats aggregate(std::span<const TrialOutcome* const> outcomes,
                    const AggregateOptions& options) {
  if (outcomes.empty()) throw std::invalid_argument("aggregate: no trial outcomes");
  CellStats s;
  s.trials = outcomes.size();
  std::vector<SplInput> spl_inputs;
  std::vector<double> spl_terms, times, llm_times, makespans;
  std::int64_t tokens_in = 0, tokens_out = 0;
  for (const TrialOutcome* o : outcomes) {
    spl_inputs.push_back({o->success, o->min_steps, o->steps});
    spl_terms.push_back(spl_term(o->success, o->min_steps, o->steps));
    s.total_llm_calls += o->llm_calls;
    s.total_cache_hits += o->cache_hits;
    tokens_in += o->tokens_in;
    tokens_out += o->tokens_out;
    if (!o->llm_time_source.empty()) s.time_sources.insert(o->llm_time_source);
    if (o->success) {
      ++s.successes;
      times.push_back(o->process_time_s);
      llm_times.push_back(o->llm_time_s);
      makespans.push_back(o->makespan_s);
    } else {
      ++s.failures[o->failure_kind];
    }
  }
  const double n = static_cast<double>(s.trials);
  s.success_rate = success_rate(s.successes, s.trials);
  s.success_rate_ci = wilson_interval(s.successes, s.trials, options.z);
  s.spl = spl(spl_inputs);
  if (times.size() == spl_terms.size()) {
    // Every trial succeeded: both bootstraps draw the same indexes, so one pass serves both.
    const std::span<const double> series[] = {spl_terms, times};
    const std::vector<Interval> intervals = bootstrap_mean_intervals(series, options.bootstrap);
    s.spl_ci = intervals[0];
    s.process_time_ci = intervals[1];
  } else {
    s.spl_ci = bootstrap_mean_interval(spl_terms, options.bootstrap);
    if (!times.empty()) s.process_time_ci = bootstrap_mean_interval(times, options.bootstrap);
  }
  if (!times.empty()) {
    s.process_time_s = mean(times);
    s.llm_time_s = mean(llm_times);
    s.makespan_s = mean(makespans);
  }
  s.llm_calls = static_cast<double>(s.total_llm_calls) / n;
  s.tokens_in = static_cast<double>(tokens_in) / n;
  s.tokens_out = static_cast<double>(tokens_out) / n;
  if (s.total_llm_calls > 0) {
    s.cache_hit_rate =
        static_cast<double>(s.total_cache_hits) / static_cast<double>(s.total_llm_calls);
  }
  return s;
}

}  // namespace lipbench
