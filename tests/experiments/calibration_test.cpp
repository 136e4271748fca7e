// `lipbench calibrate` as a library (experiments/calibration.h): the channels a planner's acts
// bring in, and a small calibration that fits Tables II and III only and records its residuals,
// seeds and trace.

#include "experiments/calibration.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <sstream>

#include "llm_backends/reference/reference_model.h"
#include "planners/planners.h"
#include "scenarios/scenario.h"

namespace lipbench::experiments {
namespace {

namespace fs = std::filesystem;

bool has(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

/// The built-in planners and the reference model without a cache: what a calibration runs.
struct CalibrationComponents {
  CalibrationComponents() {
    register_planners(registry);
    llm::register_reference_backend(backends);
  }
  CalibrationComponents(const CalibrationComponents&) = delete;
  CalibrationComponents& operator=(const CalibrationComponents&) = delete;

  PlannerRegistry registry;
  llm::LanguageModelRegistry backends;
  RunComponents components{registry, {}, [this](const llm::BackendSpec& spec, const fs::path&) {
                             return std::make_unique<llm::CachedLanguageModel>(
                                 backends.create(spec), nullptr, llm::CacheMode::off);
                           }};
};

/// A small fit of LiP-LLM's G3 cells on `misread` (one evaluation's run takes about a second).
CalibrationPlan small_plan(const fs::path& work_dir) {
  CalibrationPlan plan;
  plan.start.model = "test-model";
  plan.planners = {"lip-llm"};
  plan.channels = {"misread"};
  plan.groups = {"G3"};
  plan.jobs = 2;
  plan.work_dir = work_dir;
  return plan;
}

TEST(Calibration, ChannelsFollowTheActsThePlannersAskFor) {
  const auto lip = channels_asked_by({"lip-llm"});
  EXPECT_TRUE(has(lip, "score_temperature"));
  EXPECT_TRUE(has(lip, "edge_drop"));
  EXPECT_TRUE(has(lip, "misread"));
  EXPECT_FALSE(has(lip, "name_copy"));
  EXPECT_FALSE(has(lip, "dialogue_contradiction"));
  EXPECT_FALSE(has(lip, "dialogue_detour"));
  // Only RoCo's prompts carry environment feedback on a refused plan.
  EXPECT_FALSE(has(lip, "feedback_unread"));
  EXPECT_FALSE(has(channels_asked_by({"smart-llm"}), "feedback_unread"));
  // LiP-LLM allocates by linear programming, not in free text.
  EXPECT_FALSE(has(lip, "misallocation"));
  EXPECT_FALSE(has(lip, "constraint_noise"));
  // Every planner plans transfers between areas, whatever the form of its answers.
  EXPECT_TRUE(has(lip, "transfer_slip"));
  const auto gpt4 = channels_asked_by({"roco", "smart-llm"});
  EXPECT_TRUE(has(gpt4, "dialogue_contradiction"));
  EXPECT_TRUE(has(gpt4, "dialogue_detour"));
  EXPECT_TRUE(has(gpt4, "feedback_unread"));
  EXPECT_TRUE(has(gpt4, "misallocation"));
  EXPECT_TRUE(has(gpt4, "name_copy"));
  EXPECT_TRUE(has(gpt4, "misread"));
  EXPECT_FALSE(has(gpt4, "score_temperature"));
  EXPECT_TRUE(has(gpt4, "transfer_slip"));
  EXPECT_THROW(channels_asked_by({"oracle"}), std::invalid_argument);
  EXPECT_EQ(paper_model_pairing().at("lip-llm"), "text-davinci-003");
  EXPECT_EQ(paper_model_pairing().at("smart-llm"), "gpt-4-0613");
}

/// True when two areas of the environment have a spot of the same name.
bool areas_share_a_spot_name(const Environment& env) {
  for (std::size_t i = 0; i < env.areas.size(); ++i) {
    for (std::size_t j = i + 1; j < env.areas.size(); ++j) {
      for (const auto& a : env.areas[i].spots) {
        for (const auto& b : env.areas[j].spots) {
          if (a.name == b.name) return true;
        }
      }
    }
  }
  return false;
}

TEST(Calibration, ExperimentOneWorldsShareNoSpotNameSoSharedPlaceGroundingLeavesTheFitAlone) {
  // location_noise's grounding of shared spot names (docs/fidelity.md) adds no rate and was not
  // refitted because it never acts in a fitted trial. A shared name added to an Experiment 1
  // world would make it act there: then the profiles must be refitted.
  auto catalog = ScenarioCatalog::load(default_scenarios_dir());
  ASSERT_TRUE(catalog) << catalog.error().message;
  for (const Trial* trial : catalog->trials_of("exp1")) {
    EXPECT_FALSE(areas_share_a_spot_name(trial->env)) << trial->id;
  }
  const auto exp2 = catalog->trials_of("exp2");
  EXPECT_TRUE(std::any_of(exp2.begin(), exp2.end(),
                          [](const Trial* trial) { return areas_share_a_spot_name(trial->env); }));
}

TEST(Calibration, ItsScenarioCatalogHoldsExperimentOneOnly) {
  // Experiment 2 is the validation: its suites and trials are not even built.
  const auto catalog = load_calibration_scenarios({});
  ASSERT_NE(catalog, nullptr);
  EXPECT_TRUE(catalog->loaded("exp1"));
  EXPECT_FALSE(catalog->loaded("exp2"));
  EXPECT_FALSE(catalog->trials_of("exp1").empty());
  for (const auto& trial : catalog->trials()) EXPECT_EQ(trial.experiment, "exp1") << trial.id;
}

TEST(Calibration, FitsTablesTwoAndThreeOnlyAndRecordsResidualsAndTrace) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("calibration_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const CalibrationComponents built_in;
  const RunComponents& components = built_in.components;
  CalibrationPlan plan = small_plan(dir);
  plan.start.noise.misread = 0.3;
  plan.start.noise.name_copy = 0.7;  // not fitted: kept
  plan.max_evaluations = 2;
  plan.repeats = 1;
  plan.seed = 5;
  std::atomic<bool> stop{false};
  std::ostringstream log;
  const CalibrationResult result = calibrate(plan, components, stop, log);
  EXPECT_EQ(result.evaluations, 2);
  const auto& c = result.profile.calibration;
  ASSERT_EQ(c["trace"].size(), 2u);
  EXPECT_EQ(c["seeds"]["model_seed"], 5);
  EXPECT_EQ(c["channels"], nlohmann::json({"misread"}));
  EXPECT_EQ(result.profile.noise.name_copy, 0.7);
  EXPECT_EQ(result.profile.noise.seed, 5u);
  // G3 in A and B (Table II) and C1-C3 in A and B (Table III): LiP-LLM's 8 cells.
  ASSERT_EQ(c["residuals"].size(), 8u);
  double objective = 0;
  for (const auto& r : c["residuals"]) {
    EXPECT_TRUE(r["table"] == "II" || r["table"] == "III") << r.dump();
    EXPECT_EQ(r["method"], "lip-llm");
    objective += std::pow(r["success_residual"].get<double>(), 2) +
                 std::pow(r["spl_residual"].get<double>(), 2);
  }
  EXPECT_NEAR(objective, result.objective, 1e-9);
  EXPECT_NE(log.str().find("evaluation   2"), std::string::npos) << log.str();
  fs::remove_all(dir);
}

TEST(Calibration, ChecksTheFittedRatesOnASeedTheFitDidNotSee) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("calibration_check_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const CalibrationComponents built_in;
  const RunComponents& components = built_in.components;
  CalibrationPlan plan = small_plan(dir);
  plan.start.noise.misread = 0.5;
  plan.max_evaluations = 1;
  plan.repeats = 2;
  plan.seed = 5;
  plan.check_seed = 6;
  std::atomic<bool> stop{false};
  std::ostringstream log;
  const CalibrationResult fitted = calibrate(plan, components, stop, log);
  const auto& check = fitted.profile.calibration["check"];
  ASSERT_TRUE(check.is_object()) << fitted.profile.calibration.dump();
  EXPECT_EQ(check["model_seed"], 6);
  EXPECT_EQ(check["repeats"], 2);
  EXPECT_EQ(fitted.profile.noise.seed, 5u);  // the profile keeps the fit's seed
  EXPECT_NE(log.str().find("check on model seed 6"), std::string::npos) << log.str();

  // The check is what a fit on that seed scores at the same rates: the same trials, other draws.
  CalibrationPlan on_check_seed = plan;
  on_check_seed.start.noise = fitted.profile.noise;
  on_check_seed.seed = 6;
  on_check_seed.check_seed.reset();
  std::ostringstream other_log;
  const CalibrationResult direct = calibrate(on_check_seed, components, stop, other_log);
  EXPECT_NEAR(check["objective"].get<double>(), direct.objective, 1e-12);
  EXPECT_TRUE(direct.profile.calibration["check"].is_null());
  // At misread 0.5 the G3 trials of seed 5 and seed 6 misread differently.
  EXPECT_NE(check["objective"].get<double>(), fitted.objective);

  CalibrationPlan same_seed = plan;
  same_seed.check_seed = 5;
  EXPECT_THROW(calibrate(same_seed, components, stop, other_log), std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lipbench::experiments
