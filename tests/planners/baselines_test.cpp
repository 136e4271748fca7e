// The calibration baselines (planners/baselines/): `oracle` reaches success 1 and SPL 1 in exactly
// l_i steps on every shipped trial without a language-model call, and fails clearly without a
// reference plan; `sequential` builds the same skill list as `lip-llm` (the shared Algorithm 1)
// and executes it one skill and one robot per step.

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "harness/trial_runner.h"
#include "llm_backends/reference/reference_model.h"
#include "metrics/metrics.h"
#include "planners/planners.h"
#include "scenarios/scenario.h"
#include "scenarios/trial_setup.h"
#include "shipped_catalog.h"

namespace lipbench {
namespace {

const ScenarioCatalog& catalog() { return test::shipped_catalog(); }

const PlannerRegistry& registry() {
  static const PlannerRegistry planners = [] {
    PlannerRegistry r;
    register_planners(r);
    return r;
  }();
  return planners;
}

TrialSetup setup_of(const std::string& id) {
  const Trial* trial = catalog().find(id);
  if (!trial) throw std::runtime_error("no trial " + id);
  return make_trial_setup(*trial);
}

/// A model that must not be called: every request fails.
class NoModel : public llm::LanguageModel {
 public:
  llm::LlmResult<llm::GenerateResponse> generate(const llm::GenerateRequest&) override {
    return llm::llm_fail(llm::ErrorKind::unsupported, "no model in this test");
  }
  llm::LlmResult<llm::ScoreResponse> score(const llm::ScoreRequest&) override {
    return llm::llm_fail(llm::ErrorKind::unsupported, "no model in this test");
  }
  llm::Capabilities capabilities() const override { return {}; }
  llm::ModelIdentity identity() const override { return {"none", "", "none", {}, "1"}; }
};

/// Scores the candidates of call k so that script[k] wins, then done().
class ScriptedScores : public llm::LanguageModel {
 public:
  explicit ScriptedScores(std::vector<std::string> script) : script_(std::move(script)) {}
  llm::LlmResult<llm::GenerateResponse> generate(const llm::GenerateRequest&) override {
    return llm::llm_fail(llm::ErrorKind::unsupported, "scripted scores cannot generate");
  }
  llm::LlmResult<llm::ScoreResponse> score(const llm::ScoreRequest& request) override {
    const std::string wanted = calls_ < script_.size() ? script_[calls_] : "done()";
    ++calls_;
    llm::ScoreResponse r;
    for (const auto& c : request.candidates) r.logprobs.push_back(c == wanted ? 0.0 : -10.0);
    r.candidate_tokens.assign(request.candidates.size(), 1);
    return r;
  }
  llm::Capabilities capabilities() const override { return {}; }
  llm::ModelIdentity identity() const override { return {"scripted", "", "scripted", {}, "1"}; }

 private:
  std::vector<std::string> script_;
  std::size_t calls_ = 0;
};

/// The skills of the trace's skill_list event.
std::vector<std::string> skill_list_of(const TrialRecord& record) {
  for (const auto& e : record.trace) {
    if (e.value("event", "") == "skill_list") return e["skills"].get<std::vector<std::string>>();
  }
  return {};
}

TEST(Baselines, AreRegisteredWithTheBuiltInPlanners) {
  EXPECT_TRUE(registry().contains("oracle"));
  EXPECT_TRUE(registry().info("oracle").parameters.empty());
  ASSERT_TRUE(registry().contains("sequential"));
  std::set<std::string> params;
  for (const auto& p : registry().info("sequential").parameters) params.insert(p.name);
  EXPECT_EQ(params, (std::set<std::string>{"alpha", "scoring", "max_skills"}));
}

TEST(OracleBaseline, SucceedsWithSplOneInExactlyMinStepsOnEveryShippedTrial) {
  NoModel model;
  std::vector<SplInput> outcomes;
  std::size_t successes = 0;
  for (const Trial& trial : catalog().trials()) {
    ASSERT_TRUE(trial.min_steps) << trial.id << " has no reference plan in min_steps.json";
    auto planner = registry().create("oracle");
    const TrialRecord record = run_trial(make_trial_setup(trial), "oracle", *planner, model);
    EXPECT_TRUE(record.success) << trial.id << ": " << record.failure.value_or("");
    EXPECT_EQ(record.steps, trial.min_steps->min_steps) << trial.id;
    EXPECT_DOUBLE_EQ(record.spl, 1.0) << trial.id;
    EXPECT_EQ(record.usage.calls, 0) << trial.id;
    outcomes.push_back({record.success, record.min_steps, record.steps});
    successes += record.success ? 1 : 0;
  }
  // Experiments 1 and 2 (378 + 135) and every other experiment of the shipped scenarios.
  EXPECT_EQ(outcomes.size(), catalog().trials().size());
  EXPECT_GE(outcomes.size(), 378u + 135u);
  EXPECT_DOUBLE_EQ(success_rate(successes, outcomes.size()), 1.0);
  EXPECT_DOUBLE_EQ(spl(outcomes), 1.0);
}

TEST(OracleBaseline, WithoutAReferencePlanItFailsClearly) {
  NoModel model;
  TrialSetup setup = setup_of("exp1:A:G1-01:C1");
  setup.reference_plan.reset();
  auto planner = registry().create("oracle");
  const TrialRecord record = run_trial(setup, "oracle", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_EQ(record.failure_kind, "planner");
  EXPECT_NE(record.failure.value_or("").find("no reference plan"), std::string::npos);
  EXPECT_EQ(record.steps, 0);
}

TEST(OracleBaseline, AsyncModeWaitsForEveryRobotBeforeARound) {
  NoModel model;
  TrialOptions options;
  options.mode = ExecutionMode::async;
  const TrialSetup setup = setup_of("exp1:B:G1-03:C2");
  auto planner = registry().create("oracle");
  const TrialRecord record = run_trial(setup, "oracle", *planner, model, options);
  EXPECT_TRUE(record.success) << record.failure.value_or("");
  EXPECT_GE(record.steps, setup.min_steps);
  // Every round of the plan is proposed once, in order.
  int round = 0;
  for (const auto& e : record.trace) {
    if (e.value("event", "") != "oracle_round") continue;
    EXPECT_EQ(e["round"].get<int>(), ++round);
  }
  EXPECT_EQ(round, setup.min_steps);
}

TEST(SequentialBaseline, ExecutesLipLlmsSkillListOneRobotPerStep) {
  auto model = llm::make_reference_model({});
  int trials = 0;
  for (const Trial* trial : catalog().trials_of("exp1")) {
    if (trial->env_name != "B" || trial->group != "G1") continue;
    ++trials;
    const TrialSetup setup = make_trial_setup(*trial);
    auto lip = registry().create("lip-llm");
    auto sequential = registry().create("sequential");
    const TrialRecord lip_record = run_trial(setup, "lip-llm", *lip, *model);
    const TrialRecord record = run_trial(setup, "sequential", *sequential, *model);
    const std::vector<std::string> list = skill_list_of(record);
    EXPECT_EQ(list, skill_list_of(lip_record)) << trial->id;
    ASSERT_FALSE(list.empty()) << trial->id;
    EXPECT_TRUE(record.success) << trial->id << ": " << record.failure.value_or("");
    EXPECT_EQ(record.steps, static_cast<int>(list.size())) << trial->id;
    EXPECT_EQ(record.usage.generate_calls, 0) << trial->id << ": no dependency graph";
    EXPECT_EQ(record.usage.score_calls, static_cast<long long>(list.size()) + 1) << trial->id;
    std::map<int, int> skills_per_step;
    for (const auto& e : record.timeline) ++skills_per_step[e.step];
    for (const auto& [step, n] : skills_per_step) EXPECT_EQ(n, 1) << trial->id << " step " << step;
    EXPECT_GE(record.steps, lip_record.steps) << trial->id;
  }
  EXPECT_EQ(trials, 45);
}

TEST(SequentialBaseline, FailsWhenNoRobotCanExecuteTheNextSkill) {
  ScriptedScores model(
      {"pick_and_place(red block, blue block)", "pick_and_place(blue block, middle)"});
  auto planner = registry().create("sequential");
  const TrialRecord record = run_trial(setup_of("exp1:A:G1-01:C1"), "sequential", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_EQ(record.failure_kind, "planner");
  EXPECT_EQ(record.failure.value_or(""),
            "no robot can execute skill 2 (pick_and_place(blue block, middle)) now");
  EXPECT_EQ(record.steps, 1);
}

TEST(SequentialBaseline, ModelFailureIsAnErroredTrial) {
  NoModel model;
  auto planner = registry().create("sequential");
  const TrialRecord record = run_trial(setup_of("exp1:A:G1-01:C1"), "sequential", *planner, model);
  EXPECT_EQ(record.failure_kind, "errored");
  EXPECT_NE(record.failure.value_or("").find("LLM call failed"), std::string::npos)
      << record.failure.value_or("");
}

TEST(SequentialBaseline, RejectsMalformedParameters) {
  EXPECT_THROW(registry().create("sequential", {{"alpha", "1"}}), std::invalid_argument);
  EXPECT_THROW(registry().create("sequential", {{"scoring", "sometimes"}}), std::invalid_argument);
  EXPECT_THROW(registry().create("sequential", {{"max_skills", "0"}}), std::invalid_argument);
  EXPECT_NO_THROW(registry().create("sequential", {{"scoring", "per-candidate"}}));
}

}  // namespace
}  // namespace lipbench
