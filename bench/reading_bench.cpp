// Benchmarks of the reference model's reading of instructions (docs/reference-model.md,
// "Reading cost"), over the instructions of the dev set (experiments `dev` and `dev-c`) in the
// worlds of their trials:
// - BM_ReadInstructionFirstTime: a new instruction read by a model that has read the rest of the
//   dev set (40 instructions spread over it, each with its own lexicon that has read all the
//   others, prepared outside the timing): normalization and parse, the instruction's words the
//   model has not seen looked up in WordNet. The goal of 2 ms per new instruction is
//   measured here.
// - BM_ReadInstructionNewModel: the same with a new lexicon per reading (built outside the
//   timing): every word is looked up in WordNet, and the lexicon's tables built on first use
//   (the colour words below the four colours) are built too; a model pays this once.
// - BM_ReadInstruction: a new instruction (normalization and parse, nothing memoised; the lexicon
//   has looked each word up in WordNet before, as a model does after a few trials).
// - BM_ReadInstructionNewWorld: the parse alone of an instruction already normalized, in a world
//   the model has not read it in (a RoCo round after objects moved).
// - BM_ReadInstructionCached: the same instruction and world again (ReferenceContext::goal_for,
//   memoised per instruction text and the part of the world it reads, reading_world).
// - BM_ReadInstructionOtherConstraints: the same instruction in its world under other robot
//   constraints and reachability (another constraint's trial, another robot's view): the
//   reading of the first is reused. Compare with BM_ReadInstructionNewWorld.

#include <benchmark/benchmark.h>

#include <memory>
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

/// How many instructions BM_ReadInstructionFirstTime reads for the first time (each once).
constexpr std::size_t kFirstReadings = 40;

void BM_ReadInstructionFirstTime(benchmark::State& state) {
  const auto& readings = dev_readings();
  std::vector<std::size_t> sample;
  std::vector<std::unique_ptr<Lexicon>> lexicons;
  for (std::size_t n = 0; n < kFirstReadings; ++n) {
    const std::size_t k = n * readings.size() / kFirstReadings;
    sample.push_back(k);
    lexicons.push_back(std::make_unique<Lexicon>());
    for (std::size_t j = 0; j < readings.size(); ++j) {
      if (readings[j].text != readings[k].text)
        benchmark::DoNotOptimize(
            parse_instruction(readings[j].text, readings[j].world, *lexicons.back()));
    }
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t n = i++;
    const Reading& r = readings[sample[n]];
    benchmark::DoNotOptimize(parse_instruction(r.text, r.world, *lexicons[n]));
  }
  state.counters["instructions"] = static_cast<double>(sample.size());
}
BENCHMARK(BM_ReadInstructionFirstTime)->Unit(benchmark::kMicrosecond)->Iterations(kFirstReadings);

void BM_ReadInstructionNewModel(benchmark::State& state) {
  const auto& readings = dev_readings();
  std::size_t i = 0;
  for (auto _ : state) {
    const Reading& r = readings[i++ % readings.size()];
    state.PauseTiming();  // the lexicon's construction is the model's, not the reading's
    auto lexicon = std::make_unique<Lexicon>();
    state.ResumeTiming();
    benchmark::DoNotOptimize(parse_instruction(r.text, r.world, *lexicon));
    state.PauseTiming();
    lexicon.reset();
    state.ResumeTiming();
  }
}
BENCHMARK(BM_ReadInstructionNewModel)->Unit(benchmark::kMicrosecond);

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
