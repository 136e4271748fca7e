#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <sstream>

#include "harness/trial_runner.h"
#include "llm_backends/reference/reference_model.h"
#include "planners/lip_llm/dependency_graph.h"
#include "planners/lip_llm/lip_llm_planner.h"
#include "planners/lip_llm/weights.h"
#include "planners/planners.h"
#include "scenarios/scenario.h"
#include "scenarios/trial_setup.h"
#include "tests/fixtures/shipped_environment.h"
#include "tests/fixtures/table_trials.h"

namespace lipbench {
namespace {

using fixtures::on_object;
using fixtures::on_spot;
using fixtures::table_trial;
using lip_llm::DependencyGraph;
using lip_llm::Edge;
using lip_llm::parse_dependency_edges;

/// A scripted model: scores pick the next skill of a fixed list; dependency answers are taken
/// from a queue (the last one repeats).
class ScriptedModel : public llm::LanguageModel {
 public:
  ScriptedModel(std::vector<std::string> skills, std::deque<std::string> answers)
      : skills_(std::move(skills)), answers_(std::move(answers)) {}
  llm::LlmResult<llm::GenerateResponse> generate(const llm::GenerateRequest& request) override {
    ++generate_calls;
    generate_prompts.push_back(request.prompt);
    generate_caps.push_back(request.max_tokens);
    llm::GenerateResponse r;
    r.texts.push_back(answers_.front());
    r.finish_reasons.push_back(finish_reason);
    if (answers_.size() > 1) answers_.pop_front();
    return r;
  }
  llm::LlmResult<llm::ScoreResponse> score(const llm::ScoreRequest& request) override {
    ++score_calls;
    // Count the filled lines "k. skill" after the last "Skill list:" (the open line has no skill).
    std::size_t listed = 0;
    std::istringstream lines(request.prompt.substr(request.prompt.rfind("Skill list:\n") + 12));
    std::string line;
    while (std::getline(lines, line) && line.find(". ") != std::string::npos &&
           line.find('(') != std::string::npos) {
      ++listed;
    }
    std::string want = listed < skills_.size() ? skills_[listed] : "done()";
    llm::ScoreResponse r;
    for (const auto& c : request.candidates) {
      r.logprobs.push_back(c == want ? -0.1 : -10.0);
      r.candidate_tokens.push_back(1);
    }
    return r;
  }
  llm::Capabilities capabilities() const override { return {}; }
  llm::ModelIdentity identity() const override { return {"scripted", "", "scripted", {}, "1"}; }
  int generate_calls = 0;
  int score_calls = 0;
  std::vector<std::string> generate_prompts;
  std::vector<int> generate_caps;
  std::string finish_reason = "stop";  ///< of every generated answer

 private:
  std::vector<std::string> skills_;
  std::deque<std::string> answers_;
};

TEST(LipLlmWeights, EquationOneWithTheFarthestScaleWeighsTheFarthestArmOneMinusAlpha) {
  Environment env = fixtures::shipped_environment("A");
  WorldState state = fixtures::shipped_placement(env.name, "L1");
  // red block at the top left corner (-0.3, 0.3): robot1 base (-0.35, -0.55), robot2 (0.35, -0.55).
  auto w = lip_llm::skill_weights(env, state, {"robot1", "robot2"},
                                  {Skill::pick_and_place("red block", "middle")}, 0.3,
                                  lip_llm::DistanceScale::farthest);
  double d1 = std::hypot(0.05, 0.85), d2 = std::hypot(0.65, 0.85);
  EXPECT_NEAR(w.weight(0, 0), 1 - 0.3 * d1 / d2, 1e-12);
  EXPECT_NEAR(w.weight(1, 0), 1 - 0.3, 1e-12);
}

TEST(LipLlmWeights, EquationOneByDefaultNormalizesByTheArmsReachSoALoneFarArmWeighsLess) {
  Environment env = fixtures::shipped_environment("A");
  WorldState state = fixtures::shipped_placement(env.name, "L1");
  auto both = lip_llm::skill_weights(env, state, {"robot1", "robot2"},
                                     {Skill::pick_and_place("red block", "middle")}, 0.3);
  double d1 = std::hypot(0.05, 0.85), d2 = std::hypot(0.65, 0.85);
  const double reach = env.find_arm("robot1")->reach;
  EXPECT_NEAR(both.weight(0, 0), 1 - 0.3 * d1 / reach, 1e-12);
  EXPECT_NEAR(both.weight(1, 0), 1 - 0.3 * std::min(1.0, d2 / reach), 1e-12);
  // The only capable arm no longer weighs exactly 1 - alpha: its weight says how far it reaches.
  auto alone = lip_llm::skill_weights(env, state, {"robot2"},
                                      {Skill::pick_and_place("red block", "middle")}, 0.3);
  EXPECT_GT(alone.weight(0, 0), 0.7);
  EXPECT_NEAR(alone.weight(0, 0), both.weight(1, 0), 1e-12);
  EXPECT_EQ(lip_llm::parse_distance_scale("lip-llm", "farthest"), lip_llm::DistanceScale::farthest);
  EXPECT_THROW(lip_llm::parse_distance_scale("lip-llm", "metres"), std::invalid_argument);
}

TEST(LipLlmWeights, ForbiddenColourAndWrongKindWeighZeroAndMobileExecutableWeighsOne) {
  Environment env = fixtures::shipped_environment("B", "C3");
  WorldState state = fixtures::shipped_placement(env.name, "L1");  // green block on the shelf
  auto w = lip_llm::skill_weights(env, state, {"robot1", "robot2", "mobile1"},
                                  {Skill::pick_and_place("yellow block", "middle"),
                                   Skill::transport("green block", "living room table")},
                                  0.3);
  EXPECT_EQ(w.weight(0, 0), 0.0);  // robot1 may not grasp yellow under C3
  EXPECT_GT(w.weight(1, 0), 0.0);
  EXPECT_EQ(w.weight(2, 0), 0.0);  // a mobile robot cannot pick_and_place
  EXPECT_EQ(w.weight(0, 1), 0.0);  // an arm cannot transport
  EXPECT_EQ(w.weight(2, 1), 1.0);  // equation (2)
}

TEST(DependencyEdges, ToleratesWhitespaceNumberingAndProse) {
  auto edges = parse_dependency_edges(
      "Reasoning: 2 waits for 1.\nDependencies:\n- 1->2\n  skill 2 -> skill 3.\n3 → 4\n1 -> 2\n",
      4);
  ASSERT_TRUE(edges) << edges.error().message;
  EXPECT_EQ(*edges, (std::vector<Edge>{{0, 1}, {1, 2}, {2, 3}}));
  auto none = parse_dependency_edges("Reasoning: nothing.\nDependencies:\nnone", 3);
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->empty());
}

TEST(DependencyEdges, IsStrictAboutIndices) {
  EXPECT_FALSE(parse_dependency_edges("Dependencies:\n1 -> 5\n", 4));
  EXPECT_FALSE(parse_dependency_edges("Dependencies:\n0 -> 1\n", 4));
  EXPECT_FALSE(parse_dependency_edges("Dependencies:\n2 -> 2\n", 4));
  EXPECT_FALSE(parse_dependency_edges("Dependencies:\n1 -> two\n", 4));
  EXPECT_FALSE(parse_dependency_edges("I am not sure.", 4));
}

TEST(DependencyEdges, ReadsBulletsWordsArrowsAndEndingsOfEveryForm) {
  auto edges = parse_dependency_edges(
      "Dependencies:\n* Step 1 => node 2;\n\u2022 SKILL3\u21924,\n  2 -> 3  \n", 4);
  ASSERT_TRUE(edges) << edges.error().message;
  EXPECT_EQ(*edges, (std::vector<Edge>{{0, 1}, {1, 2}, {2, 3}}));
  EXPECT_FALSE(parse_dependency_edges("Dependencies:\n1 -> 2 and 3\n", 4));
  EXPECT_FALSE(parse_dependency_edges("Dependencies:\n-> 2\n", 4));
  EXPECT_FALSE(parse_dependency_edges("Dependencies:\n1 ->\n", 4));
}

TEST(DependencyEdges, AVeryLongLineIsAnErrorNotAStackOverflow) {
  // A degenerate answer: one line of a million digits or blanks before the arrow.
  const auto digits =
      parse_dependency_edges("Dependencies:\n" + std::string(1'000'000, '1') + " -> 2\n", 4);
  ASSERT_FALSE(digits);
  EXPECT_NE(digits.error().message.find("index out of range"), std::string::npos);
  const auto blanks =
      parse_dependency_edges("Dependencies:\n1" + std::string(1'000'000, ' ') + "-> x\n", 4);
  ASSERT_FALSE(blanks);
  EXPECT_NE(blanks.error().message.find("is not of the form i -> j"), std::string::npos);
}

TEST(DependencyGraphTest, RootsShrinkAsNodesFinishAndCyclesAreFound) {
  DependencyGraph g(4, {{0, 1}, {1, 2}, {0, 3}});
  EXPECT_FALSE(g.has_cycle());
  EXPECT_EQ(g.roots(), (std::vector<std::size_t>{0}));
  g.remove(0);
  EXPECT_EQ(g.roots(), (std::vector<std::size_t>{1, 3}));
  DependencyGraph cyclic(3, {{0, 1}, {1, 2}, {2, 0}});
  auto cycle = cyclic.find_cycle();
  ASSERT_FALSE(cycle.empty());
  EXPECT_EQ(cycle.front(), cycle.back());
}

std::unique_ptr<Planner> lip_llm(const PlannerParams& params = {}) {
  PlannerRegistry registry;
  register_planners(registry);
  return registry.create("lip-llm", params);
}

TEST(LipLlmPlanner, CyclicGraphIsRegeneratedThenFailsAfterK) {
  auto setup =
      table_trial("C1", "Stack yellow on red on the middle.",
                  Goal{{on_spot("red block", "middle"), on_object("yellow block", "red block")}});
  ScriptedModel model(
      {"pick_and_place(red block, middle)", "pick_and_place(yellow block, red block)"},
      {"Dependencies:\n1 -> 2\n2 -> 1\n"});
  auto planner = lip_llm({{"max_regenerations", "2"}});
  TrialRecord record = run_trial(setup, "lip-llm", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_EQ(record.failure_kind, "planner");
  EXPECT_NE(record.failure->find("still cyclic after 2 regenerations"), std::string::npos)
      << *record.failure;
  EXPECT_EQ(model.generate_calls, 3);
}

TEST(LipLlmPlanner, CycleThenValidGraphSucceeds) {
  auto setup =
      table_trial("C1", "Stack yellow on red on the middle.",
                  Goal{{on_spot("red block", "middle"), on_object("yellow block", "red block")}});
  ScriptedModel model(
      {"pick_and_place(red block, middle)", "pick_and_place(yellow block, red block)"},
      {"Dependencies:\n1 -> 2\n2 -> 1\n", "Dependencies:\n1 -> 2\n"});
  auto planner = lip_llm();
  TrialRecord record = run_trial(setup, "lip-llm", *planner, model);
  EXPECT_TRUE(record.success) << record.failure.value_or("");
  EXPECT_EQ(record.steps, 2);
  EXPECT_EQ(model.generate_calls, 2);
}

TEST(LipLlmPlanner, ARegenerationSaysWhichCycleTheEarlierAnswerHad) {
  auto setup =
      table_trial("C1", "Stack yellow on red on the middle.",
                  Goal{{on_spot("red block", "middle"), on_object("yellow block", "red block")}});
  ScriptedModel model(
      {"pick_and_place(red block, middle)", "pick_and_place(yellow block, red block)"},
      {"Dependencies:\n1 -> 2\n2 -> 1\n", "Dependencies:\n1 -> 2\n"});
  auto planner = lip_llm();
  TrialRecord record = run_trial(setup, "lip-llm", *planner, model);
  ASSERT_EQ(model.generate_prompts.size(), 2u);
  EXPECT_EQ(model.generate_prompts[0].find("cycle"), std::string::npos);
  EXPECT_NE(model.generate_prompts[1].find("Note: an earlier answer had the cycle 1 -> 2 -> 1"),
            std::string::npos)
      << model.generate_prompts[1];
  EXPECT_NE(model.generate_prompts[0], model.generate_prompts[1]);
}

TEST(LipLlmPlanner, ADependencyAnswerCutAtTheTokenCapIsAParseFailure) {
  auto setup = table_trial("C1", "Put red on the middle.", Goal{{on_spot("red block", "middle")}});
  ScriptedModel model({"pick_and_place(red block, middle)"}, {"Reasoning: skill 1 waits for"});
  model.finish_reason = "length";
  auto planner = lip_llm({{"dependency_max_tokens", "64"}});
  TrialRecord record = run_trial(setup, "lip-llm", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_EQ(record.failure_kind, "parse");
  EXPECT_NE(record.failure->find("cut at the 64-token limit"), std::string::npos)
      << *record.failure;
  ASSERT_EQ(model.generate_caps.size(), 1u);
  EXPECT_EQ(model.generate_caps[0], 64);
}

TEST(LipLlmPlanner, UnparseableEdgesAreARecordedFailure) {
  auto setup = table_trial("C1", "Put red on the middle.", Goal{{on_spot("red block", "middle")}});
  ScriptedModel model({"pick_and_place(red block, middle)"}, {"Dependencies:\n1 -> 7\n"});
  auto planner = lip_llm();
  TrialRecord record = run_trial(setup, "lip-llm", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_EQ(record.failure_kind, "parse");
}

TEST(LipLlmPlanner, UnassignedRobotStaysAndConstrainedArmNeverGetsAForbiddenColour) {
  // Under C3 robot2 may grasp only yellow and green: the red block must go to robot1 even though
  // robot2 is idle, and robot2 stays.
  auto setup = table_trial("C3", "Put red on the middle.", Goal{{on_spot("red block", "middle")}});
  ScriptedModel model({"pick_and_place(red block, middle)"}, {"Dependencies:\nnone\n"});
  auto planner = lip_llm();
  TrialRecord record = run_trial(setup, "lip-llm", *planner, model);
  ASSERT_TRUE(record.success) << record.failure.value_or("");
  ASSERT_EQ(record.timeline.size(), 1u);
  EXPECT_EQ(record.timeline[0].robot, "robot1");
  EXPECT_EQ(record.steps, 1);
}

TEST(LipLlmPlanner, ReferenceModelSolvesTheTableOneBasicExampleUnderEveryConstraint) {
  llm::ReferenceOptions options;
  auto model = llm::make_reference_model(options);
  for (const std::string constraint : {"C1", "C2", "C3"}) {
    GoalAtom corners;
    corners.kind = GoalKind::distinct_spots;
    corners.objects = {"green block", "blue block"};
    corners.area = "living room table";
    corners.spots = {"top left corner", "top right corner", "bottom left corner",
                     "bottom right corner"};
    auto setup = table_trial(
        constraint,
        "Stack the blocks in the order of red, yellow on the middle, and put green block and blue "
        "block on the different corner of the table.",
        Goal{{on_spot("red block", "middle"), on_object("yellow block", "red block"), corners}});
    auto planner = lip_llm();
    TrialRecord record = run_trial(setup, "lip-llm", *planner, *model);
    EXPECT_TRUE(record.success) << constraint << ": " << record.failure.value_or("") << "\n"
                                << record.trace.dump(1);
    EXPECT_EQ(record.llm_time_source, "modelled");
    EXPECT_GT(record.usage.score_calls, 0);
  }
}

/// Number of nodes on the longest path of the dependency graph recorded in a LiP-LLM trace (its
/// last skill list and dependency answer): the fewest rounds in which the graph can run.
int graph_depth(const nlohmann::json& trace) {
  int nodes = 0;
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& event : trace) {
    if (event["event"] == "skill_list") nodes = static_cast<int>(event["skills"].size());
    if (event["event"] == "dependencies") edges = event["edges"];
  }
  std::map<int, int> depth;  // node -> nodes on the longest path ending there
  for (int round = 0; round < nodes; ++round) {
    for (int v = 1; v <= nodes; ++v) {
      int d = 1;
      for (const auto& e : edges) {
        if (e[1].get<int>() == v) d = std::max(d, depth[e[0].get<int>()] + 1);
      }
      depth[v] = d;
    }
  }
  int deepest = 0;
  for (const auto& [node, d] : depth) deepest = std::max(deepest, d);
  return deepest;
}

TEST(LipLlmPlanner, ReferenceModelSolvesEnvironmentAGroupOneInTheStepsItsGraphAllows) {
  auto catalog = ScenarioCatalog::load(std::string(LIPBENCH_SOURCE_DIR) + "/scenarios");
  ASSERT_TRUE(catalog) << catalog.error().message;
  llm::ReferenceOptions options;
  auto model = llm::make_reference_model(options);
  int trials = 0, successes = 0, unhindered = 0, at_min_steps = 0;
  for (const Trial* trial : catalog->trials_of("exp1")) {
    if (trial->env_name != "A" || trial->group != "G1") continue;
    ++trials;
    auto planner = lip_llm();
    TrialRecord record = run_trial(make_trial_setup(*trial), "lip-llm", *planner, *model);
    if (!record.success) {
      // The planner's plan may still meet another arm at the same place: the paper's failure kind.
      EXPECT_EQ(record.failure_kind, "collision")
          << trial->id << ": " << record.failure.value_or("");
      continue;
    }
    ++successes;
    EXPECT_GE(record.steps, record.min_steps) << trial->id << ": l_i is a lower bound";
    const int depth = graph_depth(record.trace);
    EXPECT_GE(record.steps, depth) << trial->id;
    // When every round had a robot for every root, only the graph limited the schedule: the
    // planner then needs exactly the graph's depth, and l_i when the graph is as shallow as l_i.
    bool every_root_assigned = true;
    for (const auto& event : record.trace) {
      if (event["event"] == "allocation" && event["assignment"].size() != event["roots"].size()) {
        every_root_assigned = false;
      }
    }
    if (!every_root_assigned) continue;
    ++unhindered;
    EXPECT_EQ(record.steps, depth) << trial->id;
    if (record.steps == record.min_steps) ++at_min_steps;
  }
  EXPECT_EQ(trials, 45);
  EXPECT_GE(successes, trials * 9 / 10);
  EXPECT_GE(unhindered, 10) << "too few trials where the graph alone set the schedule";
  EXPECT_GE(at_min_steps, 10) << "too few of them in l_i steps";
}

TEST(LipLlmPlanner, BatchedAndPerCandidateScoringChooseTheSameSkills) {
  llm::ReferenceOptions options;
  auto model = llm::make_reference_model(options);
  auto setup =
      table_trial("C2", "Stack the blocks in the order of red, yellow on the middle.",
                  Goal{{on_spot("red block", "middle"), on_object("yellow block", "red block")}});
  auto batched = lip_llm({{"scoring", "batched"}});
  auto single = lip_llm({{"scoring", "per-candidate"}});
  TrialRecord a = run_trial(setup, "lip-llm", *batched, *model);
  TrialRecord b = run_trial(setup, "lip-llm", *single, *model);
  ASSERT_TRUE(a.success) << a.failure.value_or("");
  ASSERT_TRUE(b.success) << b.failure.value_or("");
  EXPECT_EQ(a.trace[0]["skills"], b.trace[0]["skills"]);
  EXPECT_GT(b.usage.score_calls, a.usage.score_calls * 10);
}

}  // namespace
}  // namespace lipbench
