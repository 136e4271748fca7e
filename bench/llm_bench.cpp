// Benchmarks of the language-model layer: a response-cache hit (goal: under 20 us), the cache key
// alone, the approximate token counter, the reference model's score of 200 candidates (goal:
// under 2 ms), and scoring 200 candidates through the openai backend against `serve` over
// loopback.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "llm/token_counter.h"
#include "llm_backends/openai_backend.h"
#include "llm_backends/openai_server.h"
#include "llm_backends/reference/reference_model.h"
#include "llm_cache/response_cache.h"

namespace lipbench::llm {
namespace {

// A model that answers instantly, so that only the layer's own cost is measured.
class InstantModel final : public LanguageModel {
 public:
  LlmResult<GenerateResponse> generate(const GenerateRequest& r) override {
    GenerateResponse out;
    out.texts.assign(static_cast<std::size_t>(r.n),
                     "1. pick_and_place(red block, middle)\n2. done()");
    out.finish_reasons.assign(static_cast<std::size_t>(r.n), "stop");
    out.stats = {count_prompt_tokens(r), 12, 0.8, LatencySource::modelled, false};
    return out;
  }
  LlmResult<ScoreResponse> score(const ScoreRequest& r) override {
    ScoreResponse out;
    for (const auto& c : r.candidates) {
      out.logprobs.push_back(-0.1 * static_cast<double>(c.size()));
      out.candidate_tokens.push_back(static_cast<int>(count_tokens(c)));
    }
    out.stats.latency_source = LatencySource::modelled;
    return out;
  }
  Capabilities capabilities() const override { return {}; }
  ModelIdentity identity() const override { return {"instant", "", "instant", {}, "1"}; }
};

// A LiP-LLM-sized prompt: about 3 000 characters of few-shot examples.
std::string long_prompt() {
  std::string p = "You are a planner for two robot arms. Skills: pick_and_place(object, target).\n";
  const char* colours[] = {"red", "blue", "yellow", "green"};
  const char* spots[] = {"top left corner", "top right corner", "bottom left corner", "middle"};
  for (int i = 0; p.size() < 3000; ++i) {
    p += "Instruction: put the " + std::string(colours[i % 4]) + " block on the " +
         spots[(i / 4) % 4] + ".\n" + std::to_string(i % 9 + 1) + ". pick_and_place(" +
         colours[i % 4] + " block, " + spots[(i / 4) % 4] + ")\n";
  }
  return p + "Instruction: stack every block on the middle.\n1. ";
}

std::vector<std::string> candidates(int n) {
  const char* colours[] = {"red", "blue", "yellow", "green"};
  const char* targets[] = {"middle",
                           "top left corner",
                           "top right corner",
                           "bottom left corner",
                           "bottom right corner",
                           "red block",
                           "blue block",
                           "yellow block",
                           "green block",
                           "red bowl",
                           "blue bowl",
                           "green bowl"};
  std::vector<std::string> out = {"done()", "stay()"};
  for (int i = 0; static_cast<int>(out.size()) < n; ++i) {
    out.push_back("pick_and_place(" + std::string(colours[i % 4]) + " block, " +
                  targets[(i / 4) % 12] + ")" + (i >= 48 ? " #" + std::to_string(i) : ""));
  }
  return out;
}

std::filesystem::path temp_file(const char* name) {
  return std::filesystem::temp_directory_path() /
         (std::string("lipbench-bench-") + std::to_string(::getpid()) + "-" + name);
}

void remove_cache(const std::filesystem::path& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::error_code ec;
    std::filesystem::remove(path.string() + suffix, ec);
  }
}

void BM_CacheHitGenerate(benchmark::State& state) {
  const auto path = temp_file("generate.sqlite");
  remove_cache(path);
  {
    auto cache = ResponseCache::open(path);
    if (!cache) throw std::runtime_error(cache.error().message);
    CachedLanguageModel model(std::make_unique<InstantModel>(), *cache, CacheMode::read_write);
    GenerateRequest r;
    r.messages = {{"system", "You plan for robots."}, {"user", long_prompt()}};
    r.max_tokens = 256;
    if (!model.generate(r)) throw std::runtime_error("first call failed");
    for (auto _ : state) {
      auto hit = model.generate(r);
      if (!hit || !hit->stats.cache_hit) state.SkipWithError("not a hit");
      benchmark::DoNotOptimize(hit);
    }
  }
  remove_cache(path);
}
BENCHMARK(BM_CacheHitGenerate)->Unit(benchmark::kMicrosecond);

void BM_CacheHitScore200(benchmark::State& state) {
  const auto path = temp_file("score.sqlite");
  remove_cache(path);
  {
    auto cache = ResponseCache::open(path);
    if (!cache) throw std::runtime_error(cache.error().message);
    CachedLanguageModel model(std::make_unique<InstantModel>(), *cache, CacheMode::read_write);
    const ScoreRequest r{long_prompt(), candidates(200)};
    if (!model.score(r)) throw std::runtime_error("first call failed");
    for (auto _ : state) {
      auto hit = model.score(r);
      if (!hit || !hit->stats.cache_hit) state.SkipWithError("not a hit");
      benchmark::DoNotOptimize(hit);
    }
  }
  remove_cache(path);
}
BENCHMARK(BM_CacheHitScore200)->Unit(benchmark::kMicrosecond);

// A miss that calls the (instant) backend and records its answer: the cost the cache adds to every
// new request of a run, writing each entry at once (argument 1, the library's default) or in
// batches of 256 (the commands' setting).
void BM_CacheMissAndStore(benchmark::State& state) {
  const auto path = temp_file("store.sqlite");
  remove_cache(path);
  {
    auto cache = ResponseCache::open(path);
    if (!cache) throw std::runtime_error(cache.error().message);
    (*cache)->set_write_batch(static_cast<std::size_t>(state.range(0)));
    CachedLanguageModel model(std::make_unique<InstantModel>(), *cache, CacheMode::read_write);
    const std::string prompt = long_prompt();
    GenerateRequest r;
    r.max_tokens = 256;
    std::int64_t i = 0;
    for (auto _ : state) {
      r.prompt = prompt + std::to_string(i++);
      auto stored = model.generate(r);
      if (!stored || stored->stats.cache_hit) state.SkipWithError("not a recorded miss");
      benchmark::DoNotOptimize(stored);
    }
  }
  remove_cache(path);
}
BENCHMARK(BM_CacheMissAndStore)->Arg(1)->Arg(256)->Unit(benchmark::kMicrosecond);

void BM_CacheKey(benchmark::State& state) {
  const ModelIdentity id{"openai", "http://127.0.0.1:8000/v1", "gpt-4", {}, "1"};
  GenerateRequest r;
  r.prompt = long_prompt();
  for (auto _ : state) benchmark::DoNotOptimize(request_key(canonical_request(id, r)));
}
BENCHMARK(BM_CacheKey)->Unit(benchmark::kMicrosecond);

void BM_CountTokens(benchmark::State& state) {
  const std::string prompt = long_prompt();
  for (auto _ : state) benchmark::DoNotOptimize(count_tokens(prompt));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * prompt.size()));
}
BENCHMARK(BM_CountTokens)->Unit(benchmark::kMicrosecond);

// A dialogue prompt: the long prompt as an "[Action Options]" section and a history of turns
// ("[robotX]:" sections), counted afresh and by a TokenCountMemo that has seen its parts (as a
// dialogue's next prompt repeats the last one's sections).
std::string dialogue_prompt(int turns) {
  std::string prompt = "[Action Options]\n" + long_prompt() + "\n[History]\n";
  for (int t = 0; t < turns; ++t) {
    prompt += "[robot" + std::to_string(t % 2 + 1) + "]:\nI am robot" + std::to_string(t % 2 + 1) +
              ", a robot arm at the living room table. I propose for this round: robot1 does "
              "pick_and_place(red block, middle); robot2 does stay(). Turn " +
              std::to_string(t) + ".\n";
  }
  return prompt;
}

void BM_CountTokensOfADialoguePrompt(benchmark::State& state) {
  const std::string prompt = dialogue_prompt(12);
  for (auto _ : state) benchmark::DoNotOptimize(count_tokens(prompt));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * prompt.size()));
}
BENCHMARK(BM_CountTokensOfADialoguePrompt)->Unit(benchmark::kMicrosecond);

void BM_CountTokensOfADialoguePromptMemoised(benchmark::State& state) {
  const std::string prompt = dialogue_prompt(12);
  const TokenCountMemo memo;
  memo.count(prompt);
  for (auto _ : state) benchmark::DoNotOptimize(memo.count(prompt));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * prompt.size()));
}
BENCHMARK(BM_CountTokensOfADialoguePromptMemoised)->Unit(benchmark::kMicrosecond);

// A LiP-LLM skill-list prompt (planners/lip_llm/prompts/skill_list.txt) on Environment A with two
// skills chosen: what Algorithm 1 asks the reference model at every step.
std::string reference_prompt() {
  std::string p =
      "### LiP-LLM skill list generation\n[Purpose and description]\nYou plan for a team of 2 "
      "robots.\n"
      "Environment:\nEnvironment A.\nAreas:\n- living room table (in the living room). Spots: top "
      "left "
      "corner, top right corner, bottom left corner, bottom right corner, middle, top side, bottom "
      "side, "
      "left side, right side, handover (handover).\nRobots:\n";
  for (const char* arm : {"robot1: robot arm at the living room table, base at (-0.35, -0.55) m",
                          "robot2: robot arm at the living room table, base at (0.35, -0.55) m"}) {
    p += std::string("- ") + arm + ", reach 1.10 m. It can grasp objects of any colour.\n";
  }
  p += "Objects:\n";
  const char* places[] = {"left side", "right side", "top side", "bottom side"};
  const char* colours[] = {"red", "blue", "yellow", "green"};
  for (int i = 0; i < 4; ++i) {
    p += std::string("- ") + colours[i] + " block: on living room table, " + places[i] +
         ". Reachable by robot1, robot2; graspable by robot1, robot2.\n";
  }
  return p +
         "[Rules]\n- Use only skills of the skill set.\n[Examples]\nInstruction: Put the red block "
         "on "
         "the middle.\nSkill list:\n1. pick_and_place(red block, middle)\n2. done()\n\n"
         "Instruction: Stack the blocks in the order of red, yellow on the middle, and put green "
         "block "
         "and blue block on the different corner of the table.\nSkill list:\n"
         "1. pick_and_place(red block, middle)\n2. pick_and_place(yellow block, red block)\n3. ";
}

// The reference model scoring 200 candidates of one prompt, as every LiP-LLM step of a trial after
// the first: the model has read this prompt's world and instruction before.
void BM_ReferenceScore200(benchmark::State& state) {
  auto model = make_reference_model({});
  const ScoreRequest r{reference_prompt(), candidates(200)};
  if (!model->score(r)) throw std::runtime_error("reference score failed");
  for (auto _ : state) {
    auto scored = model->score(r);
    if (!scored) state.SkipWithError(scored.error().message.c_str());
    benchmark::DoNotOptimize(scored);
  }
}
BENCHMARK(BM_ReferenceScore200)->Unit(benchmark::kMicrosecond);

// The same on a model that has never seen the prompt: it parses the world and the instruction and
// plans first (a trial's first step).
void BM_ReferenceScore200FirstSight(benchmark::State& state) {
  const ScoreRequest r{reference_prompt(), candidates(200)};
  for (auto _ : state) {
    state.PauseTiming();
    auto model = make_reference_model({});
    state.ResumeTiming();
    auto scored = model->score(r);
    if (!scored) state.SkipWithError(scored.error().message.c_str());
    benchmark::DoNotOptimize(scored);
  }
}
BENCHMARK(BM_ReferenceScore200FirstSight)->Unit(benchmark::kMicrosecond);

// Scoring through the HTTP path: the openai backend's echo request to serve, one request.
void BM_ServeScore200(benchmark::State& state) {
  InstantModel model;
  OpenAIServer server(model, ServerOptions{});
  if (!server.start()) throw std::runtime_error("cannot start the server");
  OpenAIOptions o;
  o.base_url = server.base_url();
  o.model = server.model_name();
  o.max_retries = 0;
  o.score_batch = 256;
  OpenAIBackend client(o);
  const ScoreRequest r{long_prompt(), candidates(200)};
  for (auto _ : state) {
    auto scored = client.score(r);
    if (!scored) state.SkipWithError(scored.error().message.c_str());
    benchmark::DoNotOptimize(scored);
  }
}
BENCHMARK(BM_ServeScore200)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lipbench::llm
