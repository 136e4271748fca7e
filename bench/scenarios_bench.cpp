// Benchmarks of the scenarios layer: loading the catalog and computing the minimal step counts
// l_i of every shipped trial (single-threaded; the goal was under 10 s for all 513).

#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>

#include "scenarios/min_steps.h"
#include "scenarios/scenario.h"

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

/// l_i of one trial: the Experiment 2 Level 3 trials that dominate the total (state.range(0):
/// instruction E2-02 or E2-07, state.range(1): constraint 1-3).
void BM_MinStepsHardTrial(benchmark::State& state) {
  const std::string id =
      "exp2:C:E2-0" + std::to_string(state.range(0)) + ":L3:C" + std::to_string(state.range(1));
  const lipbench::Trial* t = catalog().find(id);
  if (!t) {
    state.SkipWithError(("no trial " + id).c_str());
    return;
  }
  long expanded = 0, actions = 0;
  for (auto _ : state) {
    auto r = lipbench::compute_min_steps(t->env, t->initial, t->goal);
    if (!r) state.SkipWithError(r.error().message.c_str());
    if (r) expanded += r->expanded;
    if (r) actions += r->joint_actions;
  }
  state.SetLabel(id);
  state.counters["expanded"] =
      benchmark::Counter(static_cast<double>(expanded), benchmark::Counter::kAvgIterations);
  state.counters["joint_actions"] =
      benchmark::Counter(static_cast<double>(actions), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_MinStepsHardTrial)
    ->ArgsProduct({{2, 7}, {1, 2, 3}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
