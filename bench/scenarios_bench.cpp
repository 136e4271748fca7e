// Benchmarks of the scenarios layer: loading the catalog and computing the minimal step counts
// l_i of every shipped trial (single-threaded; the goal was under 10 s for all 513).

#include <benchmark/benchmark.h>

#include <stdexcept>

#include "harness/min_steps.h"
#include "harness/scenario.h"

namespace {

const lipbench::ScenarioCatalog& catalog() {
  static const lipbench::ScenarioCatalog c = [] {
    auto loaded = lipbench::ScenarioCatalog::load(lipbench::default_scenarios_dir());
    if (!loaded) throw std::runtime_error(loaded.error().message);
    return std::move(*loaded);
  }();
  return c;
}

void BM_LoadScenarioCatalog(benchmark::State& state) {
  for (auto _ : state) {
    auto loaded = lipbench::ScenarioCatalog::load(lipbench::default_scenarios_dir());
    benchmark::DoNotOptimize(loaded.ok());
  }
}
BENCHMARK(BM_LoadScenarioCatalog)->Unit(benchmark::kMillisecond);

/// l_i of the trials of one experiment (state.range(0): 0 all, 1 exp1, 2 exp2).
void BM_MinStepsAllTrials(benchmark::State& state) {
  const char* experiment = state.range(0) == 1 ? "exp1" : state.range(0) == 2 ? "exp2" : "";
  const auto trials = catalog().trials_of(experiment);
  long expanded = 0;
  for (auto _ : state) {
    for (const lipbench::Trial* t : trials) {
      auto r = lipbench::compute_min_steps(t->env, t->initial, t->goal);
      if (!r) state.SkipWithError(r.error().message.c_str());
      if (r) expanded += r->expanded;
    }
  }
  state.counters["trials"] = static_cast<double>(trials.size());
  state.counters["expanded"] =
      benchmark::Counter(static_cast<double>(expanded), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_MinStepsAllTrials)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
