#include <gtest/gtest.h>

#include <deque>

#include "scenarios/environments.h"
#include "harness/trial_runner.h"
#include "llm_backends/reference/reference_model.h"
#include "planners/planners.h"
#include "planners/roco/roco_parser.h"
#include "planners/roco/roco_planner.h"

namespace lipbench {
namespace {

Environment env_a(const std::string& constraint = "C1") {
  Environment env = builtin_environment("A");
  apply_constraint(env, constraint);
  return env;
}

const std::vector<std::string> kRobots{"robot1", "robot2"};

TEST(RocoParser, AcceptsAValidBlock) {
  auto actions = roco::parse_execute_block(
      "We agree.\nEXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\nNAME robot2 ACTION stay()\n",
      env_a(), kRobots);
  ASSERT_TRUE(actions) << actions.error().message;
  EXPECT_EQ(actions->at("robot1"), Skill::pick_and_place("red block", "middle"));
  EXPECT_EQ(actions->at("robot2"), Skill::stay());
}

TEST(RocoParser, RejectsMissingAndDuplicateRobotsUnknownSkillsAndObjects) {
  auto error = [&](const std::string& reply) {
    auto r = roco::parse_execute_block(reply, env_a(), kRobots);
    EXPECT_FALSE(r) << reply;
    return r ? std::string() : r.error().message;
  };
  EXPECT_EQ(error("I think we should wait."), "the reply has no EXECUTE block");
  EXPECT_EQ(error("EXECUTE\nNAME robot1 ACTION stay()\n"), "Robot robot2 has no action");
  EXPECT_EQ(error("EXECUTE\nNAME robot1 ACTION stay()\nNAME robot1 ACTION stay()\nNAME robot2 ACTION stay()"),
            "Robot robot1 appears more than once");
  EXPECT_NE(error("EXECUTE\nNAME robot1 ACTION fly(red block)\nNAME robot2 ACTION stay()")
                .find("Action of robot1 is not a known skill"),
            std::string::npos);
  EXPECT_EQ(error("EXECUTE\nNAME robot1 ACTION pick_and_place(purple block, middle)\nNAME robot2 ACTION stay()"),
            "Action of robot1: Object purple block does not exist");
  EXPECT_EQ(error("EXECUTE\nNAME robot9 ACTION stay()\nNAME robot1 ACTION stay()\nNAME robot2 ACTION stay()"),
            "Robot robot9 does not exist");
}

TEST(RocoFeasibility, ReportsConstraintsReachAndConflicts) {
  Environment env = env_a("C3");
  WorldState state = builtin_initial_state(env, "L1");
  auto reasons = roco::check_feasibility(
      env, state, {{"robot1", Skill::pick_and_place("green block", "middle")},
                   {"robot2", Skill::pick_and_place("yellow block", "middle")}});
  ASSERT_EQ(reasons.size(), 2u);
  EXPECT_EQ(reasons[0], "robot1: robot1 may not grasp green objects (robot constraint)");
  EXPECT_EQ(reasons[1], "robot2 and robot1 both place on middle in the same round");
  EXPECT_TRUE(roco::check_feasibility(env, state, {{"robot1", Skill::pick_and_place("red block", "middle")},
                                                   {"robot2", Skill::stay()}})
                  .empty());
}

TEST(RocoPrivateView, KeepsOnlyTheAgentsOwnRobotAndReach) {
  Environment env = env_a("C2");
  std::string observation = "Robots:\n- robot1: robot arm at the living room table.\n- robot2: robot arm.\n"
                            "Objects:\n- red block: on living room table, top left corner. Reachable by "
                            "robot1, robot2; graspable by robot2.\n";
  std::string view = private_view(observation, "robot1");
  EXPECT_EQ(view.find("- robot2:"), std::string::npos);
  EXPECT_NE(view.find("You can reach it but may not grasp it."), std::string::npos) << view;
}

/// A scripted dialogue model: answers come from a queue (the last one repeats); counts calls.
class ScriptedDialogue : public llm::LanguageModel {
 public:
  explicit ScriptedDialogue(std::deque<std::string> answers) : answers_(std::move(answers)) {}
  llm::LlmResult<llm::GenerateResponse> generate(const llm::GenerateRequest& request) override {
    ++calls;
    last_prompt = request.messages.back().content;
    llm::GenerateResponse r;
    r.texts.push_back(answers_.front());
    if (answers_.size() > 1) answers_.pop_front();
    return r;
  }
  llm::LlmResult<llm::ScoreResponse> score(const llm::ScoreRequest&) override {
    return llm::llm_fail(llm::ErrorKind::unsupported, "scripted dialogue does not score");
  }
  llm::Capabilities capabilities() const override { return {true, true, false, false}; }
  llm::ModelIdentity identity() const override { return {"scripted", "", "scripted", {}, "1"}; }
  int calls = 0;
  std::string last_prompt;

 private:
  std::deque<std::string> answers_;
};

TrialSetup red_to_middle(const std::string& constraint) {
  TrialSetup setup;
  setup.trial_id = "test:A:roco";
  setup.env = env_a(constraint);
  setup.initial = builtin_initial_state(setup.env, "L1");
  setup.instruction = "Put the red block on the middle.";
  GoalAtom atom;
  atom.kind = GoalKind::on_spot;
  atom.objects = {"red block"};
  atom.area = "living room table";
  atom.spots = {"middle"};
  setup.goal.atoms = {atom};
  setup.min_steps = 1;
  return setup;
}

std::unique_ptr<Planner> roco_planner(const PlannerParams& params = {}) {
  PlannerRegistry registry;
  register_planners(registry);
  return registry.create("roco", params);
}

TEST(RocoPlanner, InfeasibleActionsComeBackAsFeedbackAndAreReplanned) {
  // Under C3 robot2 may not grasp red: the first plan is infeasible, the second one works.
  ScriptedDialogue model({"I will do it.",
                          "EXECUTE\nNAME robot1 ACTION stay()\nNAME robot2 ACTION pick_and_place(red block, middle)",
                          "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\nNAME robot2 ACTION stay()",
                          "DONE"});
  auto planner = roco_planner();
  TrialRecord record = run_trial(red_to_middle("C3"), "roco", *planner, model);
  ASSERT_TRUE(record.success) << record.failure.value_or("") << record.trace.dump(1);
  EXPECT_EQ(record.steps, 1);
  bool feedback_seen = false;
  for (const auto& event : record.trace) {
    if (event.value("outcome", "") == "feedback") {
      feedback_seen = true;
      EXPECT_EQ(event["reasons"][0], "robot2: robot2 may not grasp red objects (robot constraint)");
    }
  }
  EXPECT_TRUE(feedback_seen);
}

TEST(RocoPlanner, HonoursTheReplanBound) {
  ScriptedDialogue model({"EXECUTE\nNAME robot1 ACTION stay()\nNAME robot2 ACTION pick_and_place(red block, middle)"});
  auto planner = roco_planner({{"max_replans", "2"}});
  TrialRecord record = run_trial(red_to_middle("C3"), "roco", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_NE(record.failure->find("no feasible plan after 2 re-plans"), std::string::npos) << *record.failure;
  // Each attempt: robot1 speaks (EXECUTE not accepted before everyone spoke, except on re-plans).
  EXPECT_EQ(model.calls, 2 + 1 + 1);
}

TEST(RocoPlanner, HonoursTheCallBoundAndTellsTheLastCallToExecute) {
  ScriptedDialogue model({"Let us think more."});
  auto planner = roco_planner({{"max_calls", "3"}, {"max_replans", "0"}});
  TrialRecord record = run_trial(red_to_middle("C1"), "roco", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_EQ(model.calls, 3);
  EXPECT_NE(model.last_prompt.find("you must output EXECUTE"), std::string::npos);
  EXPECT_NE(record.failure->find("no EXECUTE block after 3 calls"), std::string::npos);
}

TEST(RocoPlanner, ReferenceModelSucceedsOnTheTableOneBasicExample) {
  auto model = llm::make_reference_model({});
  for (const std::string constraint : {"C1", "C2", "C3"}) {
    TrialSetup setup = red_to_middle(constraint);
    setup.instruction =
        "Stack the blocks in the order of red, yellow on the middle, and put green block and blue block on "
        "the different corner of the table.";
    GoalAtom yellow;
    yellow.kind = GoalKind::on_object;
    yellow.objects = {"yellow block"};
    yellow.support = "red block";
    GoalAtom corners;
    corners.kind = GoalKind::distinct_spots;
    corners.objects = {"green block", "blue block"};
    corners.area = "living room table";
    corners.spots = {"top left corner", "top right corner", "bottom left corner", "bottom right corner"};
    setup.goal.atoms.push_back(yellow);
    setup.goal.atoms.push_back(corners);
    auto planner = roco_planner();
    TrialRecord record = run_trial(setup, "roco", *planner, *model);
    EXPECT_TRUE(record.success) << constraint << ": " << record.failure.value_or("") << "\n"
                                << record.trace.dump(1);
    EXPECT_GE(record.usage.generate_calls, 2 * record.steps);
  }
}

TEST(RocoPlanner, NameNoiseFailuresAreRecordedWithHallucinationReasons) {
  llm::ReferenceOptions options;
  options.noise.name_noise = 1.0;
  auto model = llm::make_reference_model(options);
  auto planner = roco_planner({{"max_replans", "1"}});
  TrialRecord record = run_trial(red_to_middle("C1"), "roco", *planner, *model);
  EXPECT_FALSE(record.success);
  ASSERT_TRUE(record.failure);
  EXPECT_TRUE(record.failure->find("does not exist") != std::string::npos ||
              record.failure->find("not a known skill") != std::string::npos)
      << *record.failure;
}

}  // namespace
}  // namespace lipbench
