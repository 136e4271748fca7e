// Benchmarks of the harness: the event queue under the hold model and a whole plan execution.

#include <benchmark/benchmark.h>

#include <random>

#include "harness/environments.h"
#include "harness/event_queue.h"
#include "harness/plan.h"

namespace {

/// Hold model: with N events pending, pop the earliest and push one at a random later time.
void BM_EventQueueHold(benchmark::State& state) {
  const auto pending = static_cast<std::size_t>(state.range(0));
  lipbench::EventQueue queue;
  std::mt19937_64 rng(42);
  std::exponential_distribution<double> increment(1.0);
  for (std::size_t i = 0; i < pending; ++i) queue.schedule(increment(rng), i);
  for (auto _ : state) {
    auto event = queue.pop();
    queue.schedule(event->time + increment(rng), event->payload);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EventQueueHold)->Arg(10)->Arg(1000)->Arg(100000);

}  // namespace
