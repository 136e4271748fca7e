#include "scenarios/min_steps.h"

#include <gtest/gtest.h>

#include <random>

#include "harness/rules.h"
#include "harness/simulator.h"
#include "min_steps_cases.h"
#include "scenarios/scenario.h"
#include "tests/fixtures/shipped_environment.h"

namespace lipbench {
namespace {

using testing_cases::Case;
using testing_cases::environment;
using testing_cases::small_cases;

TEST(ApplySkillEffect, PickAndPlaceEndsOnTheTargetSpotOrObject) {
  Environment env = environment("A", {"red block", "blue block"});
  WorldState s;
  s.objects["red block"] = OnSpot{"living room table", "left side"};
  s.objects["blue block"] = OnSpot{"living room table", "right side"};
  auto spot = apply_skill_effect(env, s, "robot1", Skill::pick_and_place("red block", "middle"));
  ASSERT_TRUE(spot);
  EXPECT_EQ(spot->objects.at("red block"), Location(OnSpot{"living room table", "middle"}));
  auto stacked =
      apply_skill_effect(env, s, "robot2", Skill::pick_and_place("red block", "blue block"));
  ASSERT_TRUE(stacked);
  EXPECT_EQ(stacked->objects.at("red block"), Location(OnObject{"blue block"}));
  EXPECT_EQ(stacked->objects.at("blue block"), s.objects.at("blue block"));
}

TEST(ApplySkillEffect, TransportUnloadsOnTheFirstFreeHandoverSpot) {
  Environment env = environment("B", {"red block", "blue block"});
  WorldState s;
  s.mobile_area["mobile1"] = "living room table";
  s.objects["red block"] = OnSpot{"living room table", "handover"};
  s.objects["blue block"] = OnSpot{"shelf", "shelf left"};
  auto moved = apply_skill_effect(env, s, "mobile1", Skill::transport("red block", "shelf"));
  ASSERT_TRUE(moved);
  EXPECT_EQ(moved->objects.at("red block"), Location(OnSpot{"shelf", "shelf middle"}));
  EXPECT_EQ(moved->mobile_area.at("mobile1"), "shelf");
  // The table has one handover spot: a second object cannot be unloaded while it is taken.
  s.objects["red block"] = OnSpot{"living room table", "handover"};
  auto blocked =
      apply_skill_effect(env, s, "mobile1", Skill::transport("blue block", "living room table"));
  ASSERT_FALSE(blocked);
  EXPECT_NE(blocked.error().message.find("no free handover spot"), std::string::npos);
}

TEST(PredictSyncRound, RejectsInterferingSkills) {
  Environment env = environment("A", {"red block", "blue block"});
  WorldState s;
  s.objects["red block"] = OnSpot{"living room table", "left side"};
  s.objects["blue block"] = OnSpot{"living room table", "right side"};
  auto same_object =
      predict_sync_round(env, s,
                         {{"robot1", Skill::pick_and_place("red block", "middle")},
                          {"robot2", Skill::pick_and_place("red block", "top side")}});
  EXPECT_FALSE(same_object);
  auto moved_target =
      predict_sync_round(env, s,
                         {{"robot1", Skill::pick_and_place("red block", "blue block")},
                          {"robot2", Skill::pick_and_place("blue block", "top side")}});
  EXPECT_FALSE(moved_target);
  auto same_spot = predict_sync_round(env, s,
                                      {{"robot1", Skill::pick_and_place("red block", "middle")},
                                       {"robot2", Skill::pick_and_place("blue block", "middle")}});
  EXPECT_FALSE(same_spot);
  auto fine =
      predict_sync_round(env, s,
                         {{"robot1", Skill::pick_and_place("red block", "bottom left corner")},
                          {"robot2", Skill::pick_and_place("blue block", "bottom right corner")}});
  ASSERT_TRUE(fine) << fine.error().message;
  EXPECT_EQ(fine->objects.at("red block"),
            Location(OnSpot{"living room table", "bottom left corner"}));
}

/// The model's prediction of random rounds agrees with the simulator: a round the model accepts
/// succeeds in the simulator with the predicted state; a round it rejects fails there.
TEST(PredictSyncRound, AgreesWithTheSimulatorOnRandomRounds) {
  auto catalog = ScenarioCatalog::load(std::string(LIPBENCH_SOURCE_DIR) + "/scenarios");
  ASSERT_TRUE(catalog) << catalog.error().message;
  std::mt19937 rng(7);
  int accepted = 0, rejected = 0;
  for (const char* id : {"exp1:A:G1-01:C1", "exp1:A:G4-01:C2", "exp1:B:G1-05:C3", "exp1:B:G4-08:C1",
                         "exp2:C:E2-01:L2:C1", "exp2:C:E2-03:L3:C3"}) {
    const Trial& t = *catalog->find(id);
    const auto skills = enumerate_skill_set(t.env);
    WorldState state = t.initial;
    for (int round = 0; round < 40; ++round) {
      std::map<std::string, Skill> step;
      for (const auto& robot : t.env.robot_names()) {
        std::vector<Skill> valid;
        for (const auto& skill : skills) {
          if (!skill.is_idle() && check_skill_preconditions(t.env, state, robot, skill)) {
            valid.push_back(skill);
          }
        }
        if (!valid.empty() && rng() % 4 != 0) step[robot] = valid[rng() % valid.size()];
      }
      auto predicted = predict_sync_round(t.env, state, step);
      Simulator sim(t.env, state);
      auto entries = sim.run_round(step, 1);
      bool sim_ok = !sim.collision();
      for (const auto& e : entries) sim_ok = sim_ok && e.succeeded;
      if (predicted) {
        ++accepted;
        EXPECT_TRUE(sim_ok) << id << " round " << round;
        EXPECT_EQ(sim.state(), *predicted) << id << " round " << round;
        state = *predicted;
      } else if (predicted.error().message.find("coincide") == std::string::npos) {
        ++rejected;
        // The simulator's release checks that a target object is clear and not held, not that it
        // is still where it was when the skill started; so a placement onto an object that
        // another skill of the round carries away can "succeed" there. The search rejects such
        // rounds as interfering (docs/minimal-steps.md).
        bool onto_moved_object = false;
        for (const auto& [robot, skill] : step) {
          for (const auto& [other, moved] : step) {
            onto_moved_object =
                onto_moved_object || (robot != other && skill.kind == SkillKind::pick_and_place &&
                                      skill.target == moved.object);
          }
        }
        std::string text;
        for (const auto& [robot, skill] : step) text += " " + robot + ": " + to_string(skill);
        // Interfering rounds are excluded from the search because their outcome depends on which
        // arm gets there first; the simulator may well execute them. Every other rejection (a
        // predicted collision or failure) must fail in the simulator too.
        const bool interfering = predicted.error().message.find("interfere") != std::string::npos;
        EXPECT_TRUE(!sim_ok || onto_moved_object || interfering)
            << id << " round " << round << ": " << predicted.error().message << ";" << text;
      }
    }
  }
  EXPECT_GT(accepted, 50);
  EXPECT_GT(rejected, 10);
}

TEST(ComputeMinSteps, MatchesBreadthFirstSearchOnSmallCases) {
  for (const Case& c : small_cases()) {
    auto ida = compute_min_steps(c.env, c.initial, c.goal);
    ASSERT_TRUE(ida) << c.name << ": " << ida.error().message;
    MinStepsOptions brute;
    brute.use_heuristic = false;
    brute.max_steps = 5;
    auto bfs = compute_min_steps(c.env, c.initial, c.goal, brute);
    ASSERT_TRUE(bfs) << c.name << ": " << bfs.error().message;
    EXPECT_EQ(ida->steps, bfs->steps) << c.name;
    EXPECT_EQ(ida->steps, c.expected) << c.name;
    EXPECT_NE(bfs->method.find("bfs"), std::string::npos);
  }
}

TEST(ComputeMinSteps, ReferencePlanSucceedsInTheSimulatorInExactlyThatManySteps) {
  for (const Case& c : small_cases()) {
    auto r = compute_min_steps(c.env, c.initial, c.goal);
    ASSERT_TRUE(r) << c.name;
    ASSERT_EQ(r->plan.steps.size(), static_cast<std::size_t>(r->steps));
    ExecutionResult run = execute_plan(c.env, c.initial, r->plan, ExecutionMode::sync);
    EXPECT_TRUE(run.success) << c.name;
    EXPECT_EQ(run.steps, r->steps) << c.name;
    EXPECT_TRUE(evaluate(c.goal, c.env, run.final_state).satisfied) << c.name;
    EXPECT_NE(r->method.find("verified with execute_plan"), std::string::npos);
  }
}

TEST(ComputeMinSteps, ReportsAGoalThatAlreadyHolds) {
  const Case c = small_cases().front();
  WorldState done = c.initial;
  auto plan = compute_min_steps(c.env, c.initial, c.goal);
  ASSERT_TRUE(plan);
  done = execute_plan(c.env, c.initial, plan->plan, ExecutionMode::sync).final_state;
  auto r = compute_min_steps(c.env, done, c.goal);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("already holds"), std::string::npos);
}

TEST(ComputeMinSteps, ReportsUnsolvableTrials) {
  Case c = small_cases().front();
  for (auto& arm : c.env.arms) arm.allowed_colours = {Colour::green};  // nobody grasps red or blue
  auto r = compute_min_steps(c.env, c.initial, c.goal);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("unsolvable"), std::string::npos);
}

TEST(ComputeMinSteps, GivesUpWithTheTimeAndStatesSpentWhenTheBudgetRunsOut) {
  const Case c = small_cases().back();
  MinStepsOptions no_time;
  no_time.max_seconds = 0.0;
  auto timed_out = compute_min_steps(c.env, c.initial, c.goal, no_time);
  ASSERT_FALSE(timed_out) << c.name;
  EXPECT_NE(timed_out.error().message.find("search gave up after "), std::string::npos)
      << timed_out.error().message;
  EXPECT_NE(timed_out.error().message.find(" s / "), std::string::npos);
  MinStepsOptions few_states;
  few_states.max_expansions = 1;
  auto out_of_states = compute_min_steps(c.env, c.initial, c.goal, few_states);
  ASSERT_FALSE(out_of_states) << c.name;
  EXPECT_NE(out_of_states.error().message.find("states expanded without a verified plan (budget: "
                                               "1 states"),
            std::string::npos)
      << out_of_states.error().message;
}

/// Leaving out the joint actions whose child is provably above the bound changes nothing but the
/// number of joint actions evaluated: the same states are expanded and the same plan is found.
TEST(ComputeMinSteps, PruningJointActionsKeepsTheSearchUnchanged) {
  auto catalog = ScenarioCatalog::load(std::string(LIPBENCH_SOURCE_DIR) + "/scenarios");
  ASSERT_TRUE(catalog) << catalog.error().message;
  std::vector<Case> cases = small_cases();
  // Trials whose bound at step 0 is short, so IDA* must exhaust a bound.
  for (const char* id : {"exp1:A:G4-01:C1", "exp1:A:G4-01:C3", "exp1:A:G4-10:C1", "exp1:B:G4-06:C1",
                         "exp1:A:G4-18:C3", "exp1:B:G4-09:C3"}) {
    const Trial* t = catalog->find(id);
    ASSERT_NE(t, nullptr) << id;
    cases.push_back({id, t->env, t->initial, t->goal, t->min_steps ? t->min_steps->min_steps : 0});
  }
  long pruned_actions = 0, all_actions = 0;
  for (const Case& c : cases) {
    auto pruned = compute_min_steps(c.env, c.initial, c.goal);
    MinStepsOptions plain;
    plain.prune_joint_actions = false;
    auto full = compute_min_steps(c.env, c.initial, c.goal, plain);
    ASSERT_TRUE(pruned && full) << c.name;
    EXPECT_EQ(pruned->steps, full->steps) << c.name;
    EXPECT_EQ(pruned->expanded, full->expanded) << c.name;
    EXPECT_EQ(pruned->plan.steps, full->plan.steps) << c.name;
    EXPECT_LE(pruned->joint_actions, full->joint_actions) << c.name;
    pruned_actions += pruned->joint_actions;
    all_actions += full->joint_actions;
  }
  EXPECT_LT(pruned_actions, all_actions);
}

/// The lower bound never exceeds the remaining steps along the cached reference plans.
TEST(MinStepsLowerBound, IsAdmissibleAlongEveryReferencePlan) {
  auto catalog = ScenarioCatalog::load(std::string(LIPBENCH_SOURCE_DIR) + "/scenarios");
  ASSERT_TRUE(catalog) << catalog.error().message;
  for (const auto& t : catalog->trials()) {
    ASSERT_TRUE(t.min_steps) << t.id;
    Simulator sim(t.env, t.initial);
    const int l = t.min_steps->min_steps;
    for (int k = 0; k < l; ++k) {
      auto bound = min_steps_lower_bound(t.env, sim.state(), t.goal);
      ASSERT_TRUE(bound) << t.id;
      EXPECT_LE(*bound, l - k) << t.id << " after " << k << " steps";
      sim.run_round(t.min_steps->plan.steps[static_cast<std::size_t>(k)], k + 1);
    }
  }
}

// Environment C, two blocks trading rooms through the handover spots: round 1 puts red on the
// living room table's handover spot and blue on the kitchen counter's, round 2's two transports
// carry them past each other, each unloading onto the spot the other one has just left (a
// transport loads before it unloads, so a target handover spot held by a block that leaves in the
// same round is free in time).
TEST(MinStepsLowerBound, LetsTwoBlocksTradeHandoverSpotsInOneRound) {
  const Environment env =
      environment("C", {"red block", "blue block", "yellow block", "green block"});
  const std::string table = "living room table";
  const std::string counter = "kitchen counter";
  WorldState state;
  state.mobile_area = {{"mobile1", table}, {"mobile2", counter}};
  state.objects = {{"red block", OnSpot{table, "left side"}},
                   {"blue block", OnSpot{counter, "top side"}},
                   {"yellow block", OnSpot{table, "middle"}},
                   {"green block", OnSpot{counter, "middle"}}};
  const Goal goal = testing_cases::goal_of(env, R"([
      {"on_spot": {"object": "red block", "area": "kitchen counter", "spot": "handover"}},
      {"on_spot": {"object": "blue block", "area": "living room table", "spot": "handover"}}])");
  WorldState traded = state;
  traded.objects["red block"] = OnSpot{table, "handover"};
  traded.objects["blue block"] = OnSpot{counter, "handover"};
  const auto one_left = min_steps_lower_bound(env, traded, goal);
  ASSERT_TRUE(one_left);
  EXPECT_LE(*one_left, 1);

  auto r = compute_min_steps(env, state, goal);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->steps, 2);
  Simulator sim(env, state);
  for (int k = 0; k < r->steps; ++k) {
    const auto bound = min_steps_lower_bound(env, sim.state(), goal);
    ASSERT_TRUE(bound);
    EXPECT_LE(*bound, r->steps - k) << "after " << k << " steps";
    sim.run_round(r->plan.steps[static_cast<std::size_t>(k)], k + 1);
  }
}

// An object on a mobile robot's tray stands at a robot code, outside the spot and support codes
// of a direct goal: it meets no direct atom (a sanitized build reported the out-of-range bit
// read this used to make).
TEST(MinStepsLowerBound, CountsThePlacementOfAnObjectStillOnAMobileRobot) {
  const Environment env = environment("B", {"red block", "blue block"});
  const std::string table = "living room table";
  WorldState state;
  state.mobile_area = {{"mobile1", table}};
  state.objects = {{"red block", OnRobot{"mobile1"}}, {"blue block", OnSpot{table, "middle"}}};
  const Goal goal = testing_cases::goal_of(env, R"([{"on": ["red block", "blue block"]}])");
  const auto bound = min_steps_lower_bound(env, state, goal);
  ASSERT_TRUE(bound);
  EXPECT_GE(*bound, 1);
}

}  // namespace
}  // namespace lipbench
