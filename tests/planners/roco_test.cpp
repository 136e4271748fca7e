#include <gtest/gtest.h>

#include <algorithm>
#include <deque>

#include "harness/observation.h"
#include "harness/trial_runner.h"
#include "llm_backends/reference/reference_model.h"
#include "planners/planners.h"
#include "planners/roco/roco_parser.h"
#include "planners/roco/roco_planner.h"
#include "tests/fixtures/shipped_environment.h"
#include "tests/harness/test_worlds.h"

namespace lipbench {
namespace {

Environment env_a(const std::string& constraint = "C1") {
  Environment env = fixtures::shipped_environment("A", constraint);
  return env;
}

const std::vector<std::string> kRobots{"robot1", "robot2"};

TEST(RocoParser, AcceptsAValidBlock) {
  auto actions = roco::parse_execute_block(
      "We agree.\nEXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\nNAME robot2 "
      "ACTION stay()\n",
      env_a(), kRobots);
  ASSERT_TRUE(actions) << actions.error().message;
  EXPECT_EQ(actions->at("robot1"), Skill::pick_and_place("red block", "middle"));
  EXPECT_EQ(actions->at("robot2"), Skill::stay());
}

TEST(RocoParser, AVeryLongActionLineIsAnErrorNotAStackOverflow) {
  // A degenerate reply: an action of a million characters.
  const auto actions = roco::parse_execute_block(
      "EXECUTE\nNAME robot1 ACTION " + std::string(1'000'000, 'x') + "\nNAME robot2 ACTION stay()",
      env_a(), kRobots);
  ASSERT_FALSE(actions);
  EXPECT_NE(actions.error().message.find("Action of robot1 is not a known skill"),
            std::string::npos);
}

TEST(RocoParser, AnActionLineNeedsBothKeywordsARobotAndASkill) {
  auto first_problem = [&](const std::string& line) {
    auto r = roco::parse_execute_block("EXECUTE\n" + line + "\nNAME robot2 ACTION stay()", env_a(),
                                       kRobots);
    return r ? std::string() : r.error().message;
  };
  for (const std::string line :
       {"NAME robot1 ACTION", "NAME  ACTION stay()", "NAMErobot1 ACTION stay()",
        "NAME robot1 ACTIONstay()", "name robot1 action stay()"}) {
    EXPECT_NE(first_problem(line).find("is not of the form NAME <robot> ACTION <skill>"),
              std::string::npos)
        << line;
  }
  auto spaced = roco::parse_execute_block(
      "EXECUTE\nNAME\trobot1   ACTION \t pick_and_place(red block, middle)\nNAME robot2 ACTION "
      "stay()",
      env_a(), kRobots);
  ASSERT_TRUE(spaced) << spaced.error().message;
  EXPECT_EQ(spaced->at("robot1"), Skill::pick_and_place("red block", "middle"));
}

TEST(RocoParser, RejectsMissingAndDuplicateRobotsUnknownSkillsAndObjects) {
  auto error = [&](const std::string& reply) {
    auto r = roco::parse_execute_block(reply, env_a(), kRobots);
    EXPECT_FALSE(r) << reply;
    return r ? std::string() : r.error().message;
  };
  EXPECT_EQ(error("I think we should wait."), "the reply has no EXECUTE block");
  EXPECT_EQ(error("EXECUTE\nNAME robot1 ACTION stay()\n"), "Robot robot2 has no action");
  EXPECT_EQ(error("EXECUTE\nNAME robot1 ACTION stay()\nNAME robot1 ACTION stay()\nNAME robot2 "
                  "ACTION stay()"),
            "Robot robot1 appears more than once");
  EXPECT_NE(error("EXECUTE\nNAME robot1 ACTION fly(red block)\nNAME robot2 ACTION stay()")
                .find("Action of robot1 is not a known skill"),
            std::string::npos);
  EXPECT_EQ(error("EXECUTE\nNAME robot1 ACTION pick_and_place(purple block, middle)\nNAME robot2 "
                  "ACTION stay()"),
            "Action of robot1: Object purple block does not exist");
  EXPECT_EQ(error("EXECUTE\nNAME robot9 ACTION stay()\nNAME robot1 ACTION stay()\nNAME robot2 "
                  "ACTION stay()"),
            "Robot robot9 does not exist");
}

TEST(RocoFeasibility, ReportsConstraintsReachAndConflicts) {
  Environment env = env_a("C3");
  WorldState state = fixtures::shipped_placement(env.name, "L1");
  auto reasons =
      roco::check_feasibility(env, state,
                              {{"robot1", Skill::pick_and_place("green block", "middle")},
                               {"robot2", Skill::pick_and_place("yellow block", "middle")}});
  ASSERT_EQ(reasons.size(), 2u);
  EXPECT_EQ(reasons[0], "robot1: robot1 may not grasp green objects (robot constraint)");
  EXPECT_EQ(reasons[1], "robot2 and robot1 both place on middle in the same round");
  EXPECT_TRUE(roco::check_feasibility(env, state,
                                      {{"robot1", Skill::pick_and_place("red block", "middle")},
                                       {"robot2", Skill::stay()}})
                  .empty());
}

TEST(RocoFeasibility, ArmsOfTwoAreasPlaceOnSpotsOfOneNameWithoutConflict) {
  // Environment C: the living room table and the kitchen counter both have a "middle".
  const Environment env = fixtures::shipped_environment("C");
  const WorldState state = fixtures::shipped_placement("C", "L3");
  EXPECT_TRUE(roco::check_feasibility(env, state,
                                      {{"robot1", Skill::pick_and_place("red bowl", "middle")},
                                       {"robot3", Skill::pick_and_place("red block", "middle")}})
                  .empty());
  // Two arms of one area on one spot still conflict.
  const auto reasons =
      roco::check_feasibility(env, state,
                              {{"robot1", Skill::pick_and_place("red bowl", "middle")},
                               {"robot2", Skill::pick_and_place("blue bowl", "middle")}});
  EXPECT_NE(std::find(reasons.begin(), reasons.end(),
                      "robot2 and robot1 both place on middle in the same round"),
            reasons.end());
}

TEST(RocoPrivateView, ShowsTheOtherArmsWithoutTheirConstraintsAndTheAgentsOwnReach) {
  std::string observation =
      "Robots:\n- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach 1.10 "
      "m. "
      "It can grasp only red, blue objects.\n"
      "- robot2: robot arm at the living room table, base at (0.35, -0.55) m, reach 1.10 m. It can "
      "grasp "
      "only yellow, green objects.\n"
      "Objects:\n- red block: on living room table, top left corner. Reachable by robot1, robot2; "
      "graspable "
      "by robot1.\n";
  std::string view = private_view(observation, "robot2");
  EXPECT_NE(
      view.find(
          "- robot2: robot arm at the living room table, base at (0.35, -0.55) m, reach 1.10 m. "
          "It can grasp only yellow, green objects."),
      std::string::npos)
      << view;
  EXPECT_NE(
      view.find(
          "- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach 1.10 m. "
          "It tells the others itself what it may grasp."),
      std::string::npos)
      << view;
  EXPECT_EQ(view.find("only red, blue"), std::string::npos) << view;
  EXPECT_NE(view.find("- red block: on living room table, top left corner. You can reach it but "
                      "may not grasp it."),
            std::string::npos)
      << view;
}

TEST(RocoPrivateView, TellsTheMobileRobotWhatItCanTakeFromAHandoverSpotOrItsTray) {
  Environment env = fixtures::shipped_environment("B");
  WorldState state = fixtures::shipped_placement(env.name, "L1");
  std::string observation = render_observation(env, state);
  std::string view = private_view(observation, "mobile1");
  // Environment B's shelf objects are on handover spots or need an arm; no object says the mobile
  // robot cannot reach it merely because it is not an arm.
  EXPECT_NE(view.find("- robot1: robot arm"), std::string::npos) << view;
  EXPECT_EQ(view.find("You cannot reach it."), std::string::npos) << view;
  const std::string tray =
      "Objects:\n- red block: on mobile1. No arm can reach it; a mobile robot must bring it.\n"
      "- blue block: on shelf, handover. No arm can reach it; a mobile robot must bring it.\n"
      "- green block: on blue block. No arm can reach it; a mobile robot must bring it.\n"
      "- yellow block: on living room table, middle. Reachable by robot2; graspable by robot2.\n"
      "- white block: on shelf, side. No arm can reach it; a mobile robot must bring it.\n";
  std::string areas =
      "Areas:\n- shelf (in the living room). Spots: handover (handover), side (handover).\n";
  std::string small =
      private_view(areas +
                       "Robots:\n- mobile1: mobile robot at the shelf, carries up to 2 "
                       "objects, carrying red block. It moves objects.\n" +
                       tray,
                   "mobile1");
  EXPECT_NE(small.find("- red block: on mobile1. It is on your tray."), std::string::npos) << small;
  EXPECT_NE(
      small.find(
          "- blue block: on shelf, handover. It is on a handover spot, under another object."),
      std::string::npos)
      << small;
  EXPECT_NE(
      small.find("- green block: on blue block. You cannot take it: it is not on a handover spot."),
      std::string::npos)
      << small;
  EXPECT_NE(small.find("- white block: on shelf, side. You can take it from its handover spot."),
            std::string::npos)
      << small;
}

/// A scripted dialogue model: answers come from a queue (the last one repeats); counts calls.
class ScriptedDialogue : public llm::LanguageModel {
 public:
  explicit ScriptedDialogue(std::deque<std::string> answers) : answers_(std::move(answers)) {}
  llm::LlmResult<llm::GenerateResponse> generate(const llm::GenerateRequest& request) override {
    ++calls;
    last_prompt = request.messages.back().content;
    prompts.push_back(request.prompt);
    EXPECT_EQ(request.prompt,
              request.messages.front().content + "\n" + request.messages.back().content);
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
  std::string last_prompt;           ///< the user message of the last call
  std::vector<std::string> prompts;  ///< every call's completion form (system + user)

 private:
  std::deque<std::string> answers_;
};

/// The goal that `object` stands on `spot` of the living room table.
GoalAtom on_table_spot(const std::string& object, const std::string& spot) {
  GoalAtom atom;
  atom.kind = GoalKind::on_spot;
  atom.objects = {object};
  atom.area = "living room table";
  atom.spots = {spot};
  return atom;
}

TrialSetup red_to_middle(const std::string& constraint) {
  TrialSetup setup;
  setup.trial_id = "test:A:roco";
  setup.env = env_a(constraint);
  setup.initial = fixtures::shipped_placement(setup.env.name, "L1");
  setup.instruction = "Put the red block on the middle.";
  setup.goal.atoms = {on_table_spot("red block", "middle")};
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
  ScriptedDialogue model(
      {"I will do it.",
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

TEST(RocoPlanner, MakesNumReplansDialoguesPerRoundLikeTheOriginal) {
  ScriptedDialogue model(
      {"EXECUTE\nNAME robot1 ACTION stay()\nNAME robot2 ACTION pick_and_place(red block, middle)"});
  auto planner = roco_planner({{"num_replans", "2"}, {"on_no_plan", "fail"}});
  TrialRecord record = run_trial(red_to_middle("C3"), "roco", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_NE(record.failure->find("no feasible plan after 2 dialogues"), std::string::npos)
      << *record.failure;
  // The first dialogue: robot1 and robot2 (EXECUTE counts once everyone spoke); the re-plan:
  // robot1.
  EXPECT_EQ(model.calls, 2 + 1);
  EXPECT_EQ(roco_planner()->continues_after_failed_skill(), true);
  PlannerRegistry registry;
  register_planners(registry);
  for (const auto& p : registry.info("roco").parameters) {
    if (p.name == "num_replans") {
      EXPECT_EQ(p.default_value, "5");  // run_dialog.py --num_replans
    }
    if (p.name == "episode_length") {
      EXPECT_EQ(p.default_value, "10");  // run_dialog.py --tsteps
    }
  }
}

TEST(RocoPlanner, HonoursTheCallBoundAndTellsTheLastCallToExecute) {
  ScriptedDialogue model({"Let us think more."});
  auto planner = roco_planner({{"max_calls", "3"}, {"num_replans", "1"}, {"on_no_plan", "fail"}});
  TrialRecord record = run_trial(red_to_middle("C1"), "roco", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_EQ(model.calls, 3);
  EXPECT_NE(model.last_prompt.find("this is the last call"), std::string::npos);
  EXPECT_NE(record.failure->find("the reply has no EXECUTE block"), std::string::npos)
      << *record.failure;
}

TEST(RocoPlanner, AnAllStayPlanIsRejectedWithTheFeedbackLine) {
  ScriptedDialogue model(
      {"I wait.", "EXECUTE\nNAME robot1 ACTION stay()\nNAME robot2 ACTION stay()",
       "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\nNAME robot2 ACTION stay()"});
  auto planner = roco_planner();
  TrialRecord record = run_trial(red_to_middle("C1"), "roco", *planner, model);
  ASSERT_TRUE(record.success) << record.failure.value_or("") << record.trace.dump(1);
  EXPECT_EQ(record.steps, 1);
  ASSERT_EQ(model.prompts.size(), 3u);
  EXPECT_NE(model.prompts[2].find(
                "[Environment Feedback]\nThe plan below is not feasible:\n"
                "NAME robot1 ACTION stay()\nNAME robot2 ACTION stay()\nReasons:\n"
                "You cannot all stay: the task is not complete, at least one robot must act."),
            std::string::npos)
      << model.prompts[2];
  // The earlier dialogue of the round is carried as [Previous Chat].
  EXPECT_NE(model.prompts[2].find("[Previous Chat]\n[robot1]:\nI wait.\n[robot2]:\nEXECUTE"),
            std::string::npos)
      << model.prompts[2];
}

TEST(RocoPlanner, ARoundWithoutAFeasiblePlanMovesOnAndTheEpisodeEndsAfterItsLength) {
  ScriptedDialogue model({"EXECUTE\nNAME robot1 ACTION stay()\nNAME robot2 ACTION stay()"});
  auto planner = roco_planner({{"num_replans", "2"}, {"episode_length", "3"}});
  TrialRecord record = run_trial(red_to_middle("C1"), "roco", *planner, model);
  EXPECT_FALSE(record.success);
  EXPECT_EQ(record.failure_kind, "step_limit");
  EXPECT_NE(record.failure->find("episode length of 3 rounds"), std::string::npos)
      << *record.failure;
  EXPECT_EQ(record.steps, 3);  // three rounds passed without a plan
  int moved_on = 0;
  for (const auto& event : record.trace) moved_on += event.value("event", "") == "no_plan";
  EXPECT_EQ(moved_on, 3);
}

TEST(RocoPlanner, TheEpisodeEndsWhenTheGoalHoldsWithoutWaitingForDone) {
  ScriptedDialogue model(
      {"I take the red block.",
       "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\nNAME robot2 ACTION stay()"});
  auto planner = roco_planner();
  TrialRecord record = run_trial(red_to_middle("C1"), "roco", *planner, model);
  ASSERT_TRUE(record.success) << record.failure.value_or("");
  EXPECT_EQ(model.calls, 2);
  auto waits = roco_planner({{"ends_at_goal", "false"}, {"episode_length", "2"}});
  ScriptedDialogue again(
      {"I take the red block.",
       "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\nNAME robot2 ACTION stay()",
       "DONE"});
  TrialRecord waited = run_trial(red_to_middle("C1"), "roco", *waits, again);
  EXPECT_TRUE(waited.success) << waited.failure.value_or("");
  EXPECT_EQ(again.calls, 3);
}

TEST(RocoPlanner, AFailedExecutionComesBackAsAFailedPlanAndSuccessfulRoundsAsFullHistory) {
  TrialSetup setup = red_to_middle("C1");
  const std::vector<Skill> skills = enumerate_skill_set(setup.env);
  nlohmann::json trace = nlohmann::json::array();
  ScriptedDialogue model(
      {"I take the red block.",
       "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\nNAME robot2 ACTION stay()"});
  auto planner = roco_planner();
  PlannerContext context{setup.env, setup.instruction, skills, model, ExecutionMode::sync, 10,
                         trace};
  const std::string observation = render_observation(setup.env, setup.initial);
  const std::vector<std::string> idle{"robot1", "robot2"};
  std::vector<TimelineEntry> history;
  auto step = [&](int number) {
    PlannerView view{setup.initial, observation, idle, number, history};
    return planner->propose(context, view);
  };
  ASSERT_EQ(step(1).kind, StepProposal::Kind::act);
  TimelineEntry failed;
  failed.robot = "robot1";
  failed.skill = "pick_and_place(red block, middle)";
  failed.succeeded = false;
  failed.reason = "grasp slipped";
  planner->observe(context, {failed});
  ASSERT_EQ(step(2).kind, StepProposal::Kind::act);
  const std::string& retry = model.prompts.at(2);
  EXPECT_NE(
      retry.find(
          "Plans below failed to execute, improve them:\n"
          "NAME robot1 ACTION pick_and_place(red block, middle)\nNAME robot2 ACTION stay()\n"),
      std::string::npos)
      << retry;
  EXPECT_EQ(retry.find("[History]"), std::string::npos);
  TimelineEntry done = failed;
  done.succeeded = true;
  done.reason.clear();
  planner->observe(context, {done});
  ASSERT_EQ(step(3).kind, StepProposal::Kind::act);
  const std::string& after = model.prompts.back();
  EXPECT_EQ(after.find("Plans below failed to execute"), std::string::npos) << after;
  EXPECT_NE(after.find("[History]\n== Round#0 ==\n[Chat History]\n[robot1]:\n"), std::string::npos)
      << after;
  EXPECT_NE(after.find("[Executed Action]\nNAME robot1 ACTION pick_and_place(red block, middle)\n"
                       "NAME robot2 ACTION stay()\n== Current Round ==\n"),
            std::string::npos)
      << after;
}

/// The hand-built two-arm table with a shelf and mobile1, both arms at one travel height, so that
/// robot1 moving red (bottom right) to the top left corner and robot2 moving blue (bottom left)
/// to the top right corner cross over the middle and collide, although their grasp points and
/// their place points are far apart. The goal: red and blue on those corners.
TrialSetup crossing_arms() {
  TrialSetup setup;
  setup.trial_id = "test:crossing:roco";
  setup.env = testing::two_arm_table(/*with_shelf=*/true);
  setup.env.arms[1].home.z() = setup.env.arms[0].home.z();
  setup.initial = testing::corners_state(setup.env);
  const std::string t = "living room table";
  setup.initial.objects["red block"] = OnSpot{t, "bottom right corner"};
  setup.initial.objects["blue block"] = OnSpot{t, "bottom left corner"};
  setup.initial.objects["yellow block"] = OnSpot{t, "middle"};
  setup.initial.objects["green block"] = OnSpot{t, "handover"};
  setup.instruction = "Put the red block on the top left corner and the blue one on the top right.";
  setup.goal.atoms = {on_table_spot("red block", "top left corner"),
                      on_table_spot("blue block", "top right corner")};
  setup.min_steps = 1;
  return setup;
}

const std::string kCrossingPlan =
    "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, top left corner)\n"
    "NAME robot2 ACTION pick_and_place(blue block, top right corner)\n"
    "NAME mobile1 ACTION transport(green block, shelf)";

TEST(RocoPlanner, ACollisionNoLongerFailsTheTrialAndTheNextRoundCarriesTheFailedPlan) {
  ScriptedDialogue model({"I take the red block.", "I take the blue block.", kCrossingPlan,
                          "Let us go one by one.", "Agreed.",
                          "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, top left corner)\n"
                          "NAME robot2 ACTION stay()\nNAME mobile1 ACTION stay()",
                          "Now the blue block.", "Yes.",
                          "EXECUTE\nNAME robot1 ACTION stay()\n"
                          "NAME robot2 ACTION pick_and_place(blue block, top right corner)\nNAME "
                          "mobile1 ACTION stay()"});
  auto planner = roco_planner();
  TrialRecord record = run_trial(crossing_arms(), "roco", *planner, model);
  ASSERT_TRUE(record.success) << record.failure.value_or("") << record.trace.dump(1);
  EXPECT_EQ(record.steps, 3);
  // The first round collided ...
  bool collided = false;
  for (const auto& e : record.timeline) {
    collided = collided || (e.step == 1 && e.reason.find("collision") != std::string::npos);
  }
  EXPECT_TRUE(collided);
  // ... and the next round's first prompt carries its plan.
  ASSERT_GE(model.prompts.size(), 4u);
  EXPECT_NE(
      model.prompts[3].find("Plans below failed to execute, improve them:\n"
                            "NAME robot1 ACTION pick_and_place(red block, top left corner)\n"
                            "NAME robot2 ACTION pick_and_place(blue block, top right corner)\n"
                            "NAME mobile1 ACTION transport(green block, shelf)\n"),
      std::string::npos)
      << model.prompts[3];
  int failed_executions = 0;
  for (const auto& event : record.trace) {
    if (event.value("event", "") != "failed_execution") continue;
    ++failed_executions;
    EXPECT_EQ(event["world"], "rewound");
    EXPECT_NE(event["outcome"].get<std::string>().find("collision"), std::string::npos);
  }
  EXPECT_EQ(failed_executions, 1);
  // Without continue_after_failure a collision ends the trial, as before.
  ScriptedDialogue again({"I take the red block.", "I take the blue block.", kCrossingPlan});
  auto strict = roco_planner({{"continue_after_failure", "false"}});
  TrialRecord ended = run_trial(crossing_arms(), "roco", *strict, again);
  EXPECT_FALSE(ended.success);
  EXPECT_EQ(ended.failure_kind, "collision");
  EXPECT_EQ(ended.steps, 1);
}

TEST(RocoPlanner, AFailedRoundIsRewoundToTheStateBeforeItOrKeptAsTheSimulatorLeftIt) {
  // Both handover spots of the shelf are taken: mobile1 loads the green block and fails to unload
  // it there, while robot1 puts the red block on the middle. One round only.
  TrialSetup setup = red_to_middle("C1");
  setup.env = testing::two_arm_table(/*with_shelf=*/true);
  setup.initial = testing::corners_state(setup.env);
  setup.initial.objects["yellow block"] = OnSpot{"shelf", "shelf left"};
  setup.initial.objects["blue block"] = OnSpot{"shelf", "shelf right"};
  setup.initial.objects["green block"] = OnSpot{"living room table", "handover"};
  auto run = [&](const std::string& after) {
    ScriptedDialogue model({"I take the red block.", "I stay.",
                            "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\n"
                            "NAME robot2 ACTION stay()\nNAME mobile1 ACTION transport(green "
                            "block, shelf)"});
    auto planner = roco_planner({{"episode_length", "1"}, {"after_failed_execution", after}});
    return run_trial(setup, "roco", *planner, model);
  };
  // Rewound: the red block is back on its corner, the green block on the handover spot.
  TrialRecord rewound = run("rewind");
  EXPECT_FALSE(rewound.success);
  EXPECT_EQ(rewound.failure_kind, "step_limit") << rewound.failure.value_or("");
  EXPECT_EQ(rewound.final_state, setup.initial);
  // Kept: the red block's move stands (the goal holds), mobile1 waits at the shelf with green.
  TrialRecord kept = run("keep");
  EXPECT_TRUE(kept.success) << kept.failure.value_or("");
  EXPECT_EQ(kept.final_state.objects.at("green block"), Location(OnRobot{"mobile1"}));
  EXPECT_EQ(kept.final_state.mobile_area.at("mobile1"), "shelf");
  for (const auto& record : {rewound, kept}) {
    auto mobile = std::find_if(record.timeline.begin(), record.timeline.end(),
                               [](const TimelineEntry& e) { return e.robot == "mobile1"; });
    ASSERT_NE(mobile, record.timeline.end());
    EXPECT_FALSE(mobile->succeeded);
    EXPECT_NE(mobile->reason.find("no free handover spot"), std::string::npos) << mobile->reason;
  }
  EXPECT_THROW(roco_planner({{"after_failed_execution", "undo"}}), std::invalid_argument);
}

/// The hand-built table with a spot, the right side, 5 cm beside the middle: arms placing on the
/// two at once would meet there.
Environment table_with_close_spots() {
  Environment env = testing::two_arm_table();
  env.areas[0].spots.push_back({"right side", {0.05, 0.0}, false});
  return env;
}

TEST(RocoFeasibility, APlanWhoseGoalPosesOfTwoArmsCollideIsRefused) {
  Environment env = table_with_close_spots();
  WorldState state = testing::corners_state(env);
  auto reasons =
      roco::check_feasibility(env, state,
                              {{"robot1", Skill::pick_and_place("red block", "middle")},
                               {"robot2", Skill::pick_and_place("blue block", "right side")}});
  ASSERT_EQ(reasons.size(), 1u);
  EXPECT_EQ(reasons[0],
            "Goal poses collide when both place: robot1 at (0.00, 0.00, 0.05) and robot2 at "
            "(0.05, 0.00, 0.05) are closer than 0.12 m");
  // Far apart, or one arm staying, is feasible.
  EXPECT_TRUE(
      roco::check_feasibility(env, state,
                              {{"robot1", Skill::pick_and_place("red block", "middle")},
                               {"robot2", Skill::pick_and_place("blue block", "green block")}})
          .empty());
}

TEST(RocoPlanner, GoalPosesThatCollideComeBackInTheFeedbackAndAreReplanned) {
  TrialSetup setup = red_to_middle("C1");
  setup.env = table_with_close_spots();
  setup.initial = testing::corners_state(setup.env);
  const std::string colliding =
      "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\n"
      "NAME robot2 ACTION pick_and_place(blue block, right side)";
  ScriptedDialogue model({"Both at once.", colliding,
                          "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\n"
                          "NAME robot2 ACTION stay()"});
  auto planner = roco_planner();
  TrialRecord record = run_trial(setup, "roco", *planner, model);
  ASSERT_TRUE(record.success) << record.failure.value_or("") << record.trace.dump(1);
  EXPECT_EQ(record.steps, 1);
  ASSERT_EQ(model.prompts.size(), 3u);
  EXPECT_NE(model.prompts[2].find("[Environment Feedback]\nThe plan below is not feasible:\n"
                                  "NAME robot1 ACTION pick_and_place(red block, middle)\n"
                                  "NAME robot2 ACTION pick_and_place(blue block, right side)\n"
                                  "Reasons:\nGoal poses collide when both place: robot1 at "),
            std::string::npos)
      << model.prompts[2];
}

TEST(RocoPlanner, InAsyncModeARoundWaitsForEveryRobotAndMovingOnDoesNotFailTheTrial) {
  // Every dialogue ends in an all-stay plan: each round moves on until the episode ends.
  ScriptedDialogue stays({"EXECUTE\nNAME robot1 ACTION stay()\nNAME robot2 ACTION stay()"});
  auto planner = roco_planner({{"num_replans", "1"}, {"episode_length", "3"}});
  TrialOptions async;
  async.mode = ExecutionMode::async;
  TrialRecord moved_on = run_trial(red_to_middle("C1"), "roco", *planner, stays, async);
  EXPECT_FALSE(moved_on.success);
  EXPECT_EQ(moved_on.failure_kind, "step_limit") << moved_on.failure.value_or("");
  EXPECT_EQ(moved_on.steps, 3);
  // Two skills of different lengths: the next round starts once both have ended.
  TrialSetup setup = crossing_arms();
  setup.env.arms[1].home.z() += 0.15;  // apart again: they pass over each other
  ScriptedDialogue model({"Red and blue.", "Yes.",
                          "EXECUTE\nNAME robot1 ACTION pick_and_place(red block, top left corner)\n"
                          "NAME robot2 ACTION pick_and_place(blue block, top right corner)\nNAME "
                          "mobile1 ACTION stay()"});
  auto both = roco_planner();
  TrialRecord record = run_trial(setup, "roco", *both, model, async);
  ASSERT_TRUE(record.success) << record.failure.value_or("") << record.trace.dump(1);
  EXPECT_EQ(model.calls, 3);
}

TEST(RocoPlanner, ReferenceModelSucceedsOnTheTableOneBasicExample) {
  auto model = llm::make_reference_model({});
  for (const std::string constraint : {"C1", "C2", "C3"}) {
    TrialSetup setup = red_to_middle(constraint);
    setup.instruction =
        "Stack the blocks in the order of red, yellow on the middle, and put green block and blue "
        "block on "
        "the different corner of the table.";
    GoalAtom yellow;
    yellow.kind = GoalKind::on_object;
    yellow.objects = {"yellow block"};
    yellow.support = "red block";
    GoalAtom corners;
    corners.kind = GoalKind::distinct_spots;
    corners.objects = {"green block", "blue block"};
    corners.area = "living room table";
    corners.spots = {"top left corner", "top right corner", "bottom left corner",
                     "bottom right corner"};
    setup.goal.atoms.push_back(yellow);
    setup.goal.atoms.push_back(corners);
    auto planner = roco_planner();
    TrialRecord record = run_trial(setup, "roco", *planner, *model);
    EXPECT_TRUE(record.success) << constraint << ": " << record.failure.value_or("") << "\n"
                                << record.trace.dump(1);
    EXPECT_GE(record.usage.generate_calls, 2 * record.steps);
  }
}

TEST(RocoPlanner, ReferenceModelTakesAFailedPlanApartInTheNextRound) {
  // The noiseless model moves red and blue at once, the arms cross and collide; the world is
  // rewound, and the next round, which carries the failed plan, moves one block at a time.
  auto model = llm::make_reference_model({});
  auto planner = roco_planner();
  TrialRecord record = run_trial(crossing_arms(), "roco", *planner, *model);
  ASSERT_TRUE(record.success) << record.failure.value_or("") << record.trace.dump(1);
  int failed_executions = 0;
  for (const auto& event : record.trace) {
    failed_executions += event.value("event", "") == "failed_execution";
  }
  EXPECT_EQ(failed_executions, 1);
  EXPECT_EQ(record.steps, 3);
}

TEST(RocoPlanner, ReferenceModelLetsTheLaterArmStayWhenTheGoalPosesCollide) {
  TrialSetup setup = red_to_middle("C1");
  setup.env = table_with_close_spots();
  setup.initial = testing::corners_state(setup.env);
  setup.instruction = "Put the red block on the middle and the blue block on the right side.";
  setup.goal.atoms.push_back(on_table_spot("blue block", "right side"));
  auto model = llm::make_reference_model({});
  auto planner = roco_planner();
  TrialRecord record = run_trial(setup, "roco", *planner, *model);
  ASSERT_TRUE(record.success) << record.failure.value_or("") << record.trace.dump(1);
  bool refused = false;
  for (const auto& event : record.trace) {
    for (const auto& reason : event.value("reasons", nlohmann::json::array())) {
      refused = refused || reason.get<std::string>().rfind("Goal poses collide", 0) == 0;
    }
  }
  EXPECT_TRUE(refused) << record.trace.dump(1);
  EXPECT_EQ(record.steps, 2);
}

TEST(RocoPlanner, NameNoiseFailuresAreRecordedWithHallucinationReasons) {
  llm::ReferenceOptions options;
  options.noise.name_noise = 1.0;
  auto model = llm::make_reference_model(options);
  auto planner = roco_planner({{"num_replans", "1"}, {"on_no_plan", "fail"}});
  TrialRecord record = run_trial(red_to_middle("C1"), "roco", *planner, *model);
  EXPECT_FALSE(record.success);
  ASSERT_TRUE(record.failure);
  EXPECT_TRUE(record.failure->find("does not exist") != std::string::npos ||
              record.failure->find("not a known skill") != std::string::npos)
      << *record.failure;
}

}  // namespace
}  // namespace lipbench
