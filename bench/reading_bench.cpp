// Benchmarks of the reference model's reading of instructions (docs/reference-model.md,
// "Reading cost"), over the instructions of the dev set (experiments `dev` and `dev-c`) in the
// worlds of their trials:
// - BM_ReadInstruction: a new instruction (normalization and parse, nothing memoised; the lexicon
//   has looked each word up in WordNet before, as a model does after a few trials). Goal: 2 ms.
// - BM_ReadInstructionNewWorld: the parse alone of an instruction already normalized, in a world
//   the model has not read it in (a RoCo round after objects moved).
// - BM_ReadInstructionCached: the same instruction and world again (ReferenceContext::goal_for,
//   memoised per instruction text and the part of the world it reads, reading_world).
// - BM_ReadInstructionOtherConstraints: the same instruction in its world under other robot
//   constraints and reachability (another constraint's trial, another robot's view): the
//   reading of the first is reused. Compare with BM_ReadInstructionNewWorld.

#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "harness/observation.h"
#include "llm_backends/reference/formats.h"
#include "llm_backends/reference/instruction.h"
#include "llm_backends/reference/lexicon.h"
#include "scenarios/scenario.h"

namespace lipbench::llm::reference {
namespace {

/// One instruction of the dev set in the world of one of its trials.
struct Reading {
  std::string text;
  TextWorld world;
};

/// One trial per instruction of the dev set (its first), with the world its observation renders.
const std::vector<Reading>& dev_readings() {
  static const std::vector<Reading> readings = [] {
    auto catalog = ScenarioCatalog::load(default_scenarios_dir());
    if (!catalog) throw std::runtime_error(catalog.error().message);
    std::vector<Reading> out;
    std::string last_text;
    for (const char* experiment : {"dev", "dev-c"}) {
      for (const Trial* t : catalog->trials_of(experiment)) {
        if (t->text == last_text) continue;
        last_text = t->text;
        auto world = parse_world_text(render_observation(t->env, t->initial));
        if (!world) throw std::runtime_error(world.error().message);
        out.push_back({t->text, *world});
      }
    }
    return out;
  }();
  return readings;
}

void BM_ReadInstruction(benchmark::State& state) {
  const auto& readings = dev_readings();
  const Lexicon lexicon;
  for (const auto& r : readings)
    benchmark::DoNotOptimize(parse_instruction(r.text, r.world, lexicon));
  std::size_t i = 0;
  for (auto _ : state) {
    const Reading& r = readings[i++ % readings.size()];
    benchmark::DoNotOptimize(parse_instruction(r.text, r.world, lexicon));
  }
  state.counters["instructions"] = static_cast<double>(readings.size());
}
BENCHMARK(BM_ReadInstruction)->Unit(benchmark::kMicrosecond);

void BM_ReadInstructionNewWorld(benchmark::State& state) {
  const auto& readings = dev_readings();
  const Lexicon lexicon;
  std::vector<std::string> normalized;
  for (const auto& r : readings) normalized.push_back(normalize_instruction(r.text, lexicon));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % readings.size();
    benchmark::DoNotOptimize(parse_normalized_instruction(normalized[k], readings[k].world));
  }
}
BENCHMARK(BM_ReadInstructionNewWorld)->Unit(benchmark::kMicrosecond);

void BM_ReadInstructionCached(benchmark::State& state) {
  const auto& readings = dev_readings();
  const ReferenceNoise noise;
  const InstructionWords words;
  const ReferenceContext context(noise, words);
  for (const auto& r : readings) benchmark::DoNotOptimize(context.goal_for(r.world, r.text));
  std::size_t i = 0;
  for (auto _ : state) {
    const Reading& r = readings[i++ % readings.size()];
    benchmark::DoNotOptimize(context.goal_for(r.world, r.text));
  }
}
BENCHMARK(BM_ReadInstructionCached)->Unit(benchmark::kMicrosecond);

void BM_ReadInstructionOtherConstraints(benchmark::State& state) {
  const auto& readings = dev_readings();
  const ReferenceNoise noise;
  const InstructionWords words;
  const ReferenceContext context(noise, words);
  std::vector<TextWorld> constrained;
  for (const auto& r : readings) {
    benchmark::DoNotOptimize(context.goal_for(r.world, r.text));
    TextWorld w = r.world;
    for (auto& robot : w.robots) robot.allowed_colours = {"red"};
    for (auto& object : w.objects) object.reachable_by.clear();
    constrained.push_back(std::move(w));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % readings.size();
    benchmark::DoNotOptimize(context.goal_for(constrained[k], readings[k].text));
  }
}
BENCHMARK(BM_ReadInstructionOtherConstraints)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace lipbench::llm::reference
