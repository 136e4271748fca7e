// Benchmarks of the harness: the event queue under the hold model and a whole plan execution.

#include <benchmark/benchmark.h>

#include <functional>
#include <queue>
#include <random>
#include <vector>

#include "harness/event_queue.h"
#include "harness/plan.h"
#include "tests/fixtures/shipped_environment.h"

namespace {

/// Hold model: with N events pending, pop the earliest and push one at a random later time.
void BM_EventQueueHold(benchmark::State& state) {
  const auto pending = static_cast<std::size_t>(state.range(0));
  lipbench::EventQueue queue;
  // Exponential increments drawn before timing, so that the loop measures the queue, not the RNG.
  std::mt19937_64 rng(42);
  std::exponential_distribution<double> exponential(1.0);
  std::vector<double> increments(4096);
  for (double& x : increments) x = exponential(rng);
  for (std::size_t i = 0; i < pending; ++i) queue.schedule(increments[i % increments.size()], i);
  std::size_t next = 0;
  for (auto _ : state) {
    auto event = queue.pop();
    queue.schedule(event->time + increments[next++ & 4095], event->payload);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EventQueueHold)->Arg(10)->Arg(1000)->Arg(100000)->Arg(1000000);

/// Baseline in the same run: std::priority_queue of plain (time, sequence, payload) events under
/// the same hold model, without cancellation.
void BM_StdPriorityQueueHoldBaseline(benchmark::State& state) {
  struct Event {
    double time;
    std::uint64_t sequence;
    std::uint64_t payload;
    bool operator>(const Event& o) const {
      return time > o.time || (time == o.time && sequence > o.sequence);
    }
  };
  const auto pending = static_cast<std::size_t>(state.range(0));
  std::priority_queue<Event, std::vector<Event>, std::greater<>> queue;
  std::mt19937_64 rng(42);
  std::exponential_distribution<double> exponential(1.0);
  std::vector<double> increments(4096);
  for (double& x : increments) x = exponential(rng);
  std::uint64_t sequence = 0;
  for (std::size_t i = 0; i < pending; ++i) {
    queue.push({increments[i % increments.size()], sequence++, i});
  }
  std::size_t next = 0;
  for (auto _ : state) {
    Event e = queue.top();
    queue.pop();
    queue.push({e.time + increments[next++ & 4095], sequence++, e.payload});
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StdPriorityQueueHoldBaseline)->Arg(10)->Arg(1000)->Arg(100000)->Arg(1000000);

}  // namespace

namespace {

constexpr const char* kTenStepPlanC = R"json({"steps": [
 {"robot1": "pick_and_place(red block, middle)", "robot2": "pick_and_place(blue block, handover)"},
 {"mobile1": "transport(blue block, kitchen counter)", "robot1": "pick_and_place(yellow block, red block)"},
 {"robot3": "pick_and_place(blue block, middle)"},
 {"robot2": "pick_and_place(green block, yellow block)"},
 {"robot3": "pick_and_place(blue block, handover)"},
 {"mobile2": "transport(blue block, living room table)"},
 {"robot2": "pick_and_place(blue block, green block)"},
 {"robot1": "pick_and_place(red bowl, bottom left corner)"},
 {"robot2": "pick_and_place(blue bowl, bottom right corner)"},
 {"robot1": "pick_and_place(yellow bowl, top left corner)", "robot2": "pick_and_place(green bowl, top right corner)"}
]})json";

/// Executes a 10-step plan with arms and both mobile robots in Environment C (sync mode).
void BM_ExecuteTenStepPlanEnvironmentC(benchmark::State& state) {
  lipbench::Environment env = lipbench::fixtures::shipped_environment("C");
  lipbench::WorldState initial = lipbench::fixtures::shipped_placement(env.name, "L1");
  auto plan = lipbench::parse_plan(kTenStepPlanC, "bench", env);
  if (!plan) {
    state.SkipWithError(plan.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    auto result = lipbench::execute_plan(env, initial, *plan, lipbench::ExecutionMode::sync);
    if (!result.success) state.SkipWithError(result.failure->reason.c_str());
    benchmark::DoNotOptimize(result.makespan);
  }
}
BENCHMARK(BM_ExecuteTenStepPlanEnvironmentC)->Unit(benchmark::kMillisecond);

/// Executes a plan of state.range(0) steps in Environment C (sync mode): robot1 moves the red
/// block to a free spot of its table and back, again and again. Time per step must not grow
/// with the plan's length (the ratio of the per-step times of the two sizes shows it).
void BM_ExecuteLongPlan(benchmark::State& state) {
  lipbench::Environment env = lipbench::fixtures::shipped_environment("C");
  lipbench::WorldState initial = lipbench::fixtures::shipped_placement(env.name, "L1");
  const auto& origin = std::get<lipbench::OnSpot>(initial.objects.at("red block"));
  const lipbench::Area* area = env.find_area(origin.area);
  std::string free_spot;
  for (const auto& spot : area->spots) {
    if (!spot.handover && !initial.object_at_spot(origin.area, spot.name)) free_spot = spot.name;
  }
  lipbench::Plan plan;
  for (std::int64_t i = 0; i < state.range(0); ++i) {
    const std::string& target = i % 2 == 0 ? free_spot : origin.spot;
    plan.steps.push_back({{"robot1", lipbench::Skill::pick_and_place("red block", target)}});
  }
  for (auto _ : state) {
    auto result = lipbench::execute_plan(env, initial, plan, lipbench::ExecutionMode::sync);
    if (!result.success) state.SkipWithError(result.failure->reason.c_str());
    benchmark::DoNotOptimize(result.makespan);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ExecuteLongPlan)->Arg(1000)->Arg(4000)->Arg(16000)->Unit(benchmark::kMillisecond);

}  // namespace
