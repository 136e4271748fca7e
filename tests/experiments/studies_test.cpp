// The studies of a reproduction: the ablation and same-model tables from outcomes, their
// Markdown, CSV and report sections, and both studies run end to end on a few trials.

#include "experiments/studies.h"

#include <gtest/gtest.h>

#include <map>
#include <unistd.h>

#include "experiments/run_directory.h"
#include "llm_backends/reference/reference_model.h"
#include "planners/planners.h"

namespace lipbench::experiments {
namespace {

namespace fs = std::filesystem;

TrialOutcome outcome(const std::string& trial, const std::string& planner, bool success) {
  TrialOutcome o;
  o.key = {trial, planner, 0};
  o.parts = *split_trial_id(trial);
  o.success = success;
  o.failure_kind = success ? "" : "goal";
  o.min_steps = 2;
  o.steps = 2;
  o.mode = "sync";
  // As the run writes it: the registered display name.
  const std::map<std::string, std::string> names{
      {"lip-llm", "LiP-LLM"}, {"roco", "RoCo"}, {"smart-llm", "SMART-LLM"}};
  if (auto it = names.find(planner); it != names.end()) o.planner_name = it->second;
  return o;
}

TEST(AblationTable, TheRunAsItWasOnTheAblationsTrialsThenARowPerChannel) {
  std::vector<TrialOutcome> as_run, without;
  for (int i = 1; i <= 4; ++i) {
    const std::string a = "exp1:A:G1-0" + std::to_string(i) + ":C1";
    const std::string b = "exp1:B:G1-0" + std::to_string(i) + ":C1";
    as_run.push_back(outcome(a, "roco", i <= 1));
    as_run.push_back(outcome(b, "roco", false));  // not among the ablation's trials
    as_run.push_back(outcome(a, "lip-llm", true));
    without.push_back(outcome(a, "roco", i <= 3));
    without.push_back(outcome(a, "lip-llm", true));
  }
  const StudyTable table = ablation_table(as_run, {{"name_noise", without}});
  EXPECT_EQ(table.id, "ablation");
  EXPECT_EQ(table.planners, (std::vector<std::string>{"lip-llm", "roco"}));
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0].label, "as run");
  EXPECT_EQ(table.rows[0].cells.at("roco").trials, 4u);
  EXPECT_DOUBLE_EQ(table.rows[0].cells.at("roco").success_rate, 0.25);
  EXPECT_EQ(table.rows[1].label, "without name_noise");
  EXPECT_DOUBLE_EQ(table.rows[1].cells.at("roco").success_rate, 0.75);
  EXPECT_NEAR(table.rows[1].cells.at("roco").success_rate_ci.lower, 0.3006, 5e-4);  // Wilson 3/4

  const std::string markdown = studies_markdown({table});
  EXPECT_NE(markdown.find("| without name_noise | all | 1.00 [0.51, 1.00] / 1.00"),
            std::string::npos)
      << markdown;
  const std::string csv = studies_csv({table});
  EXPECT_NE(csv.find("ablation,without name_noise,,roco,RoCo,4,3,0.750000,"), std::string::npos)
      << csv;
}

TEST(SameModelTable, PerExperimentTheRunAsPairedThenEachModel) {
  std::vector<TrialOutcome> paired, model;
  for (const std::string t : {"exp1:A:G1-01:C1", "exp2:C:E1-01:L1:C1"}) {
    paired.push_back(outcome(t, "lip-llm", true));
    paired.push_back(outcome(t, "smart-llm", false));
    model.push_back(outcome(t, "lip-llm", false));
    model.push_back(outcome(t, "smart-llm", true));
  }
  const StudyTable table =
      same_model_table("LiP-LLM on a, SMART-LLM on b", paired, {{"reference:profile=b", model}});
  ASSERT_EQ(table.rows.size(), 4u);
  EXPECT_EQ(table.rows[0].label, "as paired");
  EXPECT_EQ(table.rows[0].experiment, "exp1");
  EXPECT_EQ(table.rows[1].label, "reference:profile=b");
  EXPECT_EQ(table.rows[1].cells.at("smart-llm").successes, 1u);
  EXPECT_EQ(table.rows[1].cells.at("smart-llm").trials, 1u);
  EXPECT_EQ(table.rows[3].experiment, "exp2");
  EXPECT_NE(table.note.find("LiP-LLM on a, SMART-LLM on b"), std::string::npos);
}

TEST(StudySections, ReadTheTablesBackFromStudiesJson) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("study_sections_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_TRUE(study_sections(dir).empty());
  const StudyTable table =
      ablation_table({outcome("exp1:A:G1-01:C1", "roco", false)},
                     {{"edge_drop", {outcome("exp1:A:G1-01:C1", "roco", true)}}});
  write_text(dir / "studies.json", studies_json({table}).dump());
  const auto sections = study_sections(dir);
  ASSERT_EQ(sections.size(), 1u);
  EXPECT_EQ(sections[0].id, "ablation");
  EXPECT_NE(sections[0].body.find("<td>without edge_drop</td>"), std::string::npos)
      << sections[0].body;
  write_text(dir / "studies.json", "{ not json");
  const auto broken = study_sections(dir);
  ASSERT_EQ(broken.size(), 1u);
  EXPECT_NE(broken[0].body.find("cannot be shown"), std::string::npos);
  fs::remove_all(dir);
}

TEST(RunStudies, AblationAndSameModelRunOnlyWhatTheReproductionDoesNotHold) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("studies_" + std::to_string(getpid()));
  fs::remove_all(dir);
  PlannerRegistry registry;
  register_planners(registry);
  llm::LanguageModelRegistry backends;
  llm::register_reference_backend(backends);
  std::vector<std::string> opened;
  RunComponents components{registry, {}, [&](const llm::BackendSpec& spec, const fs::path&) {
                             opened.push_back(spec.to_string());
                             return std::make_unique<llm::CachedLanguageModel>(
                                 backends.create(spec), nullptr, llm::CacheMode::off);
                           }};
  RunPlan plan;
  plan.selection.experiment = "exp1";
  plan.selection.envs = {"A"};
  plan.selection.groups = {"G2"};
  plan.selection.constraints = {"C1", "C2"};
  plan.planners = {"lip-llm", "smart-llm"};
  plan.models.default_model = llm::BackendSpec::parse("reference:name_noise=0.5");
  plan.models.per_planner["lip-llm"] = llm::BackendSpec::parse("reference");
  plan.models.cache_mode = llm::CacheMode::off;
  plan.keep_trace = false;
  plan.jobs = 2;
  plan.out = dir;
  plan.write_report = false;
  plan.quiet = true;
  std::atomic<bool> stop{false};
  ASSERT_EQ(run_experiments(plan, components, stop).status, RunStatus::complete);
  const std::size_t main_trials = read_run_records(trials_path(dir)).records.size();

  StudyPlan studies;
  studies.ablation_channels = {"name_noise"};
  studies.ablation_selection = plan.selection;
  studies.ablation_selection.constraints = {"C1"};
  studies.same_model = {llm::BackendSpec::parse("reference")};
  opened.clear();
  const StudyOutcome outcome = run_studies(plan, studies, components, stop);
  EXPECT_EQ(outcome.status, RunStatus::complete);
  // The ablation sets the rate to 0 in every planner's model; the same-model run needs only
  // SMART-LLM, LiP-LLM ran on that model already.
  EXPECT_EQ(opened, (std::vector<std::string>{"reference:name_noise=0", "reference"}));
  const RunRecords same = read_run_records(trials_path(dir / "same-model" / "1-reference"));
  ASSERT_FALSE(same.outcomes.empty());
  for (const auto& o : same.outcomes) EXPECT_EQ(o.key.planner, "smart-llm");
  EXPECT_EQ(same.outcomes.size(), main_trials / 2);
  const RunRecords ablation =
      read_run_records(trials_path(dir / "ablation" / "without-name_noise"));
  EXPECT_EQ(ablation.outcomes.size(), main_trials / 2);  // C1 of C1, C2

  ASSERT_EQ(outcome.tables.size(), 2u);
  const StudyTable& ablation_table = outcome.tables[0];
  ASSERT_EQ(ablation_table.rows.size(), 2u);
  EXPECT_EQ(ablation_table.rows[0].cells.at("smart-llm").trials, main_trials / 4);
  // Without wrong names SMART-LLM's free text is right again.
  EXPECT_GT(ablation_table.rows[1].cells.at("smart-llm").success_rate,
            ablation_table.rows[0].cells.at("smart-llm").success_rate);
  const StudyTable& same_table = outcome.tables[1];
  ASSERT_EQ(same_table.rows.size(), 2u);  // exp1: as paired, reference
  EXPECT_EQ(same_table.rows[1].cells.at("lip-llm").trials, main_trials / 2);
  EXPECT_TRUE(fs::exists(dir / "studies.md"));
  EXPECT_TRUE(fs::exists(dir / "studies.csv"));
  EXPECT_EQ(study_sections(dir).size(), 2u);

  // Again: the extra runs are resumed, nothing runs twice.
  opened.clear();
  EXPECT_EQ(run_studies(plan, studies, components, stop).status, RunStatus::complete);
  EXPECT_EQ(read_run_records(trials_path(dir / "same-model" / "1-reference")).outcomes.size(),
            same.outcomes.size());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lipbench::experiments
