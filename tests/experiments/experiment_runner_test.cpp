// The runner as a library: a planner whose factory throws fails its own trials (naming it)
// while the others run, and the records and manifest of such a run.

#include "experiments/experiment_runner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <map>

#include "experiments/run_directory.h"
#include "llm_backends/reference/reference_model.h"
#include "planners/planners.h"

namespace lipbench::experiments {
namespace {

namespace fs = std::filesystem;

/// A registry with the reference backend only.
llm::LanguageModelRegistry reference_backends() {
  llm::LanguageModelRegistry backends;
  llm::register_reference_backend(backends);
  return backends;
}

/// Opens each model of `backends` without a response cache; `backends` must outlive it.
ModelOpener uncached_opener(const llm::LanguageModelRegistry& backends) {
  return [&backends](const llm::BackendSpec& spec, const fs::path&) {
    return std::make_unique<llm::CachedLanguageModel>(backends.create(spec), nullptr,
                                                      llm::CacheMode::off);
  };
}

/// Exp. 1, Environment A, G1 under C1 on the reference model, uncached, two jobs, into `dir`.
RunPlan one_group_plan(const fs::path& dir) {
  RunPlan plan;
  plan.selection.experiment = "exp1";
  plan.selection.envs = {"A"};
  plan.selection.groups = {"G1"};
  plan.selection.constraints = {"C1"};
  plan.models.default_model = llm::BackendSpec::parse("reference");
  plan.models.cache_mode = llm::CacheMode::off;
  plan.jobs = 2;
  plan.out = dir;
  return plan;
}

TEST(RunExperiments, APlannerWhoseFactoryThrowsFailsItsOwnTrialsOnly) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("experiment_runner_factory_" + std::to_string(getpid()));
  fs::remove_all(dir);
  PlannerRegistry registry;
  register_planners(registry);
  registry.add({"broken", "a planner that cannot be made", {}, "Broken"},
               [](const PlannerParams&) -> std::unique_ptr<Planner> {
                 throw std::runtime_error("no model file");
               });
  const llm::LanguageModelRegistry backends = reference_backends();
  const RunComponents components{registry, {}, uncached_opener(backends)};
  RunPlan plan = one_group_plan(dir);
  plan.planners = {"roco", "broken"};
  std::atomic<bool> stop{false};
  const RunOutcome outcome = run_experiments(plan, components, stop);
  EXPECT_EQ(outcome.status, RunStatus::complete);
  EXPECT_EQ(outcome.ran, 30u);
  const RunRecords records = read_run_records(trials_path(dir));
  ASSERT_EQ(records.outcomes.size(), 30u);
  int broken = 0;
  for (std::size_t i = 0; i < records.outcomes.size(); ++i) {
    if (records.outcomes[i].key.planner != "broken") continue;
    ++broken;
    EXPECT_EQ(records.outcomes[i].failure_kind, "planner");
    const std::string failure = records.records[i]["failure"].get<std::string>();
    EXPECT_NE(failure.find("planner broken could not be made: no model file"), std::string::npos)
        << failure;
  }
  EXPECT_EQ(broken, 15);
  EXPECT_EQ(read_manifest(dir)["status"], "complete");
  EXPECT_TRUE(fs::exists(dir / "tables.md"));
  fs::remove_all(dir);
}

TEST(RunExperiments, RecordsAndTablesShowEachPlannerByItsRegisteredDisplayName) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("experiment_runner_names_" + std::to_string(getpid()));
  fs::remove_all(dir);
  PlannerRegistry registry;
  register_planners(registry);
  registry.add({"named", "the oracle under a display name of its own", {}, "My Planner"},
               [&registry](const PlannerParams&) { return registry.create("oracle", {}); });
  const llm::LanguageModelRegistry backends = reference_backends();
  const RunComponents components{registry, {}, uncached_opener(backends)};
  RunPlan plan = one_group_plan(dir);
  plan.planners = {"named", "oracle@again"};
  std::atomic<bool> stop{false};
  ASSERT_EQ(run_experiments(plan, components, stop).status, RunStatus::complete);
  const RunRecords records = read_run_records(trials_path(dir));
  ASSERT_EQ(records.outcomes.size(), 30u);
  for (const auto& o : records.outcomes) {
    EXPECT_EQ(o.planner_name, o.key.planner == "named" ? "My Planner" : "Oracle@again");
  }
  std::ifstream in(dir / "tables.md");
  const std::string tables((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(tables.find("| My Planner |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| Oracle@again |"), std::string::npos) << tables;
  EXPECT_EQ(tables.find("| named |"), std::string::npos) << tables;
  fs::remove_all(dir);
}

/// `value` without the fields, at any depth, that measure the machine (docs/performance.md).
nlohmann::json without_timings(nlohmann::json value) {
  if (value.is_object()) {
    for (const char* field : {"planner_time_s", "process_time_s", "time_s", "time_ci"}) {
      value.erase(field);
    }
  }
  if (value.is_structured()) {
    for (auto& item : value) item = without_timings(item);
  }
  return value;
}

/// The records of DIR/trials.jsonl by trial and planner (the lines of a run of two jobs are in
/// the order the trials ended), without their timings.
std::map<std::string, nlohmann::json> records_without_timings(const fs::path& dir) {
  std::map<std::string, nlohmann::json> out;
  std::ifstream in(trials_path(dir));
  for (std::string line; std::getline(in, line);) {
    nlohmann::json record = without_timings(nlohmann::json::parse(line));
    const std::string key =
        record["trial"].get<std::string>() + " " + record["planner"].get<std::string>();
    EXPECT_TRUE(out.emplace(key, std::move(record)).second) << key;
  }
  return out;
}

TEST(RunExperiments, ARunOfSomeExperimentsGivesWhatTheFullCatalogGives) {
  const fs::path root =
      fs::path(::testing::TempDir()) / ("experiment_runner_scope_" + std::to_string(getpid()));
  fs::remove_all(root);
  PlannerRegistry registry;
  register_planners(registry);
  const llm::LanguageModelRegistry backends = reference_backends();
  RunPlan plan = one_group_plan(root / "own");
  plan.selection.experiment = "exp2,exp1";
  plan.selection.envs = {};
  plan.selection.groups = {"G3", "E2"};
  std::atomic<bool> stop{false};
  // The run's own catalog: the trials of exp1 and exp2 only.
  const RunComponents own{registry, {}, uncached_opener(backends)};
  ASSERT_EQ(run_experiments(plan, own, stop).status, RunStatus::complete);
  const RunComponents full{registry, {}, uncached_opener(backends), load_plan_scenarios({}, "all")};
  ASSERT_TRUE(full.scenarios->loaded("dev"));
  plan.out = root / "full";
  ASSERT_EQ(run_experiments(plan, full, stop).status, RunStatus::complete);
  const auto records = records_without_timings(root / "own");
  EXPECT_EQ(records.size(), 3u * (15 * 2 + 15 * 3));
  EXPECT_EQ(records, records_without_timings(root / "full"));
  EXPECT_EQ(read_manifest(root / "own")["run"], read_manifest(root / "full")["run"]);
  const auto tables = [](const fs::path& dir) {
    std::ifstream in(dir / "tables.json");
    return without_timings(nlohmann::json::parse(in));
  };
  EXPECT_EQ(tables(root / "own"), tables(root / "full"));
  EXPECT_EQ(tables(root / "own")["tables"].size(), 4u);
  fs::remove_all(root);
}

}  // namespace
}  // namespace lipbench::experiments
