// Benchmarks of whole trials and of the reference model's answers, the cost that `lipbench
// reproduce` multiplies by its 1539 trials (docs/performance.md):
//  * BM_Trial/<planner>: one trial of a built-in planner with the reference model, averaged over a
//    fixed sample of 17 trials (every 32nd of the catalog's 513, both experiments, all three
//    environments), on a fresh model per pass, as a run meets each trial's prompts the first
//    time. No response cache: its cost is BM_CacheMissAndStore's.
//  * BM_ReferenceAnswer/<format>: the reference model answering the first prompt of each format
//    that those trials send (LiP-LLM skill list and dependencies, RoCo dialogue, SMART-LLM
//    decomposition, coalition and allocation), on a model that has not seen it before.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "harness/planner.h"
#include "harness/trial_runner.h"
#include "llm_backends/reference/reference_model.h"
#include "planners/planners.h"
#include "scenarios/scenario.h"
#include "scenarios/trial_setup.h"

namespace {

using namespace lipbench;

const ScenarioCatalog& catalog() {
  static const ScenarioCatalog c = [] {
    auto loaded = ScenarioCatalog::load(default_scenarios_dir());
    if (!loaded) throw std::runtime_error(loaded.error().message);
    return std::move(*loaded);
  }();
  return c;
}

/// Every 32nd trial of both experiments: 17 trials.
const std::vector<TrialSetup>& sample() {
  static const std::vector<TrialSetup> setups = [] {
    std::vector<TrialSetup> out;
    std::vector<const Trial*> all = catalog().trials_of("exp1");
    for (const Trial* t : catalog().trials_of("exp2")) all.push_back(t);
    for (std::size_t i = 0; i < all.size(); i += 32) out.push_back(make_trial_setup(*all[i]));
    return out;
  }();
  return setups;
}

const PlannerRegistry& registry() {
  static const PlannerRegistry r = [] {
    PlannerRegistry registry;
    register_planners(registry);
    return registry;
  }();
  return r;
}

void BM_Trial(benchmark::State& state, const std::string& planner_name) {
  const auto& setups = sample();
  TrialOptions options;
  std::size_t trials = 0, successes = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto model = llm::make_reference_model({});
    state.ResumeTiming();
    for (const TrialSetup& setup : setups) {
      auto planner = registry().create(planner_name);
      TrialRecord record = run_trial(setup, planner_name, *planner, *model, options);
      successes += record.success ? 1 : 0;
      benchmark::DoNotOptimize(record);
    }
    trials += setups.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(trials));
  state.counters["trial_ms"] =
      benchmark::Counter(static_cast<double>(trials) / 1000.0,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["success"] =
      trials ? static_cast<double>(successes) / static_cast<double>(trials) : 0.0;
}

/// A model that answers through another and keeps the first request of each prompt format (the
/// prompt's first line, "### ...", names the format).
class FirstRequestOfEachFormat final : public llm::LanguageModel {
 public:
  using Request = std::variant<llm::GenerateRequest, llm::ScoreRequest>;
  explicit FirstRequestOfEachFormat(llm::LanguageModel& inner) : inner_(inner) {}
  llm::LlmResult<llm::GenerateResponse> generate(const llm::GenerateRequest& r) override {
    keep(r.is_chat() ? r.messages.front().content : r.prompt, r);
    return inner_.generate(r);
  }
  llm::LlmResult<llm::ScoreResponse> score(const llm::ScoreRequest& r) override {
    keep(r.prompt, r);
    return inner_.score(r);
  }
  llm::Capabilities capabilities() const override { return inner_.capabilities(); }
  llm::ModelIdentity identity() const override { return inner_.identity(); }
  const std::map<std::string, Request>& requests() const { return requests_; }

 private:
  void keep(const std::string& text, Request request) {
    std::string format = text.substr(0, text.find('\n'));
    if (format.rfind("### ", 0) == 0) format.erase(0, 4);
    for (char& c : format) c = c == ' ' ? '-' : static_cast<char>(std::tolower(c));
    std::lock_guard lock(mutex_);
    requests_.emplace(format, std::move(request));
  }
  llm::LanguageModel& inner_;
  std::mutex mutex_;
  std::map<std::string, Request> requests_;
};

/// The first request of each format that the first sample trial sends with each LLM planner,
/// by format name; recorded on first use (not at static initialisation, when the catalog's own
/// statics may not be ready).
const std::map<std::string, FirstRequestOfEachFormat::Request>& first_requests() {
  static const std::map<std::string, FirstRequestOfEachFormat::Request> requests = [] {
    auto model = llm::make_reference_model({});
    FirstRequestOfEachFormat recorder(*model);
    for (const char* p : {"lip-llm", "roco", "smart-llm"}) {
      auto planner = registry().create(p);
      run_trial(sample().front(), p, *planner, recorder, TrialOptions{});
    }
    return recorder.requests();
  }();
  return requests;
}

void BM_ReferenceAnswer(benchmark::State& state, const std::string& format) {
  const auto it = first_requests().find(format);
  if (it == first_requests().end()) {
    state.SkipWithError(("no request of format " + format + " in the sample trial").c_str());
    return;
  }
  const FirstRequestOfEachFormat::Request& request = it->second;
  for (auto _ : state) {
    state.PauseTiming();
    auto model = llm::make_reference_model({});
    state.ResumeTiming();
    if (const auto* g = std::get_if<llm::GenerateRequest>(&request)) {
      auto answer = model->generate(*g);
      if (!answer) state.SkipWithError(answer.error().message.c_str());
      benchmark::DoNotOptimize(answer);
    } else {
      auto answer = model->score(std::get<llm::ScoreRequest>(request));
      if (!answer) state.SkipWithError(answer.error().message.c_str());
      benchmark::DoNotOptimize(answer);
    }
  }
}

/// Registers BM_Trial for each built-in LLM planner and BM_ReferenceAnswer for each prompt format
/// of the reference model (registration runs before benchmark_main's main()).
const bool registered = [] {
  for (const char* p : {"lip-llm", "roco", "smart-llm"}) {
    benchmark::RegisterBenchmark((std::string("BM_Trial/") + p).c_str(), BM_Trial, std::string(p))
        ->Unit(benchmark::kMillisecond);
  }
  for (const char* format : {"lip-llm-skill-list-generation", "lip-llm-dependency-graph-generation",
                             "roco-dialogue", "smart-llm-task-decomposition",
                             "smart-llm-coalition-formation", "smart-llm-task-allocation"}) {
    benchmark::RegisterBenchmark((std::string("BM_ReferenceAnswer/") + format).c_str(),
                                 BM_ReferenceAnswer, std::string(format))
        ->Unit(benchmark::kMicrosecond);
  }
  return true;
}();

}  // namespace
