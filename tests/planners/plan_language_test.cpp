#include <gtest/gtest.h>

#include <random>
#include <string>

#include "planners/smart_llm/plan_language.h"
#include "scenarios/scenario.h"

namespace lipbench {
namespace {

using smart_llm::parse_plan_language;
using smart_llm::render_plan_language;
using namespace std::string_literals;

/// Environment A (two arms at the living room table) from the scenario catalog.
const Environment& env_a() {
  static const Environment env = [] {
    auto data = load_environment_file(default_scenarios_dir() + "/environments/A.json");
    if (!data) throw std::runtime_error(data.error().message);
    return data->env;
  }();
  return env;
}

std::string error_of(const std::string& text) {
  auto plan = parse_plan_language(text, env_a());
  return plan ? std::string("<parsed>") : plan.error().message;
}

TEST(PlanLanguage, ParsesParallelGroupsAsSteps) {
  auto plan = parse_plan_language(
      "plan:\n"
      "  parallel:\n"
      "    robot1: pick_and_place(red block, middle)\n"
      "    robot2: pick_and_place(green block, top right corner)\n"
      "  parallel:\n"
      "    robot2: pick_and_place(yellow block, red block)\n"
      "end\n",
      env_a());
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_EQ(plan->steps.size(), 2u);
  EXPECT_EQ(plan->steps[0].at("robot1"), Skill::pick_and_place("red block", "middle"));
  EXPECT_EQ(plan->steps[0].at("robot2"), Skill::pick_and_place("green block", "top right corner"));
  EXPECT_EQ(plan->steps[1].size(), 1u);
  EXPECT_EQ(plan->steps[1].at("robot2"), Skill::pick_and_place("yellow block", "red block"));
}

TEST(PlanLanguage, SequenceLinesAreStepsOfTheirOwnAndStayIsLeftOut) {
  auto plan = parse_plan_language(
      "plan:\n"
      "sequence:\n"
      "robot1: pick_and_place(red block, middle)\n"
      "robot1: pick_and_place(yellow block, red block)\n"
      "parallel:\n"
      "robot1: stay()\n"
      "robot2: pick_and_place(blue block, top left corner)\n"
      "end",
      env_a());
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_EQ(plan->steps.size(), 3u);
  EXPECT_EQ(plan->steps[0].at("robot1"), Skill::pick_and_place("red block", "middle"));
  EXPECT_EQ(plan->steps[1].at("robot1"), Skill::pick_and_place("yellow block", "red block"));
  EXPECT_EQ(plan->steps[2].count("robot1"), 0u);
  EXPECT_EQ(plan->steps[2].at("robot2"), Skill::pick_and_place("blue block", "top left corner"));
}

TEST(PlanLanguage, IgnoresIndentationCommentsBlankLinesFencesAndCarriageReturns) {
  auto plan = parse_plan_language(
      "# Two skills in two steps.\r\n"
      "```\r\n"
      "\r\n"
      "plan:   # the plan\r\n"
      "\tparallel:\r\n"
      "robot1:pick_and_place( red block ,middle )  # first\r\n"
      "            parallel:\r\n"
      "  robot2 : pick_and_place(yellow block, red block)\r\n"
      "end\r\n"
      "```\r\n"
      "# done\r\n",
      env_a());
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_EQ(plan->steps.size(), 2u);
  EXPECT_EQ(plan->steps[0].at("robot1"), Skill::pick_and_place("red block", "middle"));
}

TEST(PlanLanguage, AnEmptyPlanHasNoSteps) {
  auto plan = parse_plan_language("plan:\nend\n", env_a());
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_TRUE(plan->steps.empty());
}

TEST(PlanLanguage, RenderedPlansParseBackUnchanged) {
  Plan plan;
  plan.steps.push_back({{"robot1", Skill::pick_and_place("red block", "middle")},
                        {"robot2", Skill::pick_and_place("blue block", "top left corner")}});
  plan.steps.push_back({});
  plan.steps.push_back({{"robot2", Skill::pick_and_place("yellow block", "red block")}});
  const std::string text = render_plan_language(plan, env_a());
  auto back = parse_plan_language(text, env_a());
  ASSERT_TRUE(back) << back.error().message << "\n" << text;
  EXPECT_EQ(back->steps, plan.steps);
}

TEST(PlanLanguage, SyntaxErrorsNameTheirLine) {
  EXPECT_EQ(error_of(""), "line 1: missing 'plan:'; the text has no plan");
  EXPECT_EQ(
      error_of("Here is the plan.\nplan:\nend\n"),
      "line 1: expected 'plan:' before 'Here is the plan.' (the plan starts with a line 'plan:')");
  EXPECT_EQ(error_of("plan:\n  parallel:\n    robot1: pick_and_place(red block, middle)\n"),
            "line 3: missing 'end' of the plan opened on line 1");
  EXPECT_EQ(
      error_of("plan:\n  robot1: pick_and_place(red block, middle)\nend\n"),
      "line 2: robot line outside a group; start a group with 'parallel:' or 'sequence:' first");
  EXPECT_EQ(error_of("plan:\n  parallel:\nend\n"),
            "line 3: empty 'parallel:' group opened on line 2; each group needs at least one "
            "'<robot>: <skill>' line");
  EXPECT_EQ(error_of("plan:\n  parallel:\n    robot1 pick_and_place(red block, middle)\nend\n"),
            "line 3: expected '<robot>: <skill>', 'parallel:', 'sequence:' or 'end', got 'robot1 "
            "pick_and_place(red block, middle)'");
  EXPECT_EQ(
      error_of("plan:\n  parallel:\n    robot1: pick_and_place(red block, middle)\nend\nThanks!\n"),
      "line 5: text after the 'end' of line 4: 'Thanks!'");
  EXPECT_EQ(error_of("plan:\n  loop:\nend\n").substr(0, 29), "line 2: unknown block 'loop:'");
  EXPECT_EQ(error_of("plan:\n  parallel: robot1: stay()\nend\n"),
            "line 2: 'parallel:' must stand on a line of its own");
  EXPECT_EQ(error_of("plan:\n  parallel:\n    robot1: done()\nend\n"),
            "line 3: done() is not a plan step; the plan ends with 'end'");
  EXPECT_NE(error_of("plan:\n  parallel:\n    robot1: pick_and_place(red block)\nend\n")
                .find("line 3: pick_and_place takes 2 arguments"),
            std::string::npos);
  EXPECT_EQ(error_of("plan:\n  parallel:\n    robot1: fly(red block)\nend\n").substr(0, 8),
            "line 3: ");
  EXPECT_EQ(error_of("plan:\n  parallel:\n    robot1: stay()\n  plan:\nend\n"),
            "line 4: 'plan:' inside the plan opened on line 1; plans do not nest");
}

TEST(PlanLanguage, UnknownRobotsObjectsSpotsAndAreasNameTheirLine) {
  const std::string head =
      "plan:\n  parallel:\n    robot1: pick_and_place(red block, middle)\n  parallel:\n";
  EXPECT_EQ(error_of(head + "    robot9: stay()\nend\n"),
            "line 5: unknown robot 'robot9' (robots: robot1, robot2)");
  EXPECT_EQ(error_of(head + "    robot2: pick_and_place(purple block, middle)\nend\n"),
            "line 5: unknown object 'purple block'");
  EXPECT_EQ(error_of(head + "    robot2: pick_and_place(red cube, middle)\nend\n"),
            "line 5: unknown object 'red cube'");
  EXPECT_EQ(
      error_of(head + "    robot2: pick_and_place(blue block, far corner)\nend\n").substr(0, 8),
      "line 5: ");
  EXPECT_NE(error_of(head + "    robot2: pick_and_place(blue block, far corner)\nend\n")
                .find("far corner"),
            std::string::npos);
  EXPECT_NE(error_of(head + "    robot2: transport(blue block, kitchen)\nend\n").find("line 5: "),
            std::string::npos);
  EXPECT_EQ(
      error_of(head + "    robot2: stay()\n    robot2: stay()\nend\n"),
      "line 6: robot2 appears twice in the parallel group opened on line 4 (first on line 5); "
      "a robot does one skill per step");
}

TEST(PlanLanguage, HostileInputIsRejectedWithoutCrashing) {
  // A very long line, anywhere in the text.
  EXPECT_EQ(error_of("plan:\n# " + std::string(5000, 'x') + "\nend\n"),
            "line 2: line is 5002 bytes long, more than the 1000 allowed");
  EXPECT_EQ(error_of("plan:\n  parallel:\n    robot1: pick_and_place(" + std::string(100000, 'a') +
                     ", middle)\nend\n")
                .substr(0, 16),
            "line 3: line is ");
  // Deep nesting of groups, of plans and of parentheses.
  std::string groups = "plan:\n";
  for (int i = 0; i < 100000; ++i) groups += "parallel:\n";
  EXPECT_EQ(
      error_of(groups + "end\n"),
      "line 3: 'parallel:' nested inside the 'parallel:' group opened on line 2; groups cannot "
      "nest (plan: > group > robot lines)");
  std::string plans;
  for (int i = 0; i < 100000; ++i) plans += "plan:\n";
  EXPECT_EQ(error_of(plans), "line 2: 'plan:' inside the plan opened on line 1; plans do not nest");
  const std::string parens = std::string(400, '(') + std::string(400, ')');
  EXPECT_EQ(
      error_of("plan:\n  parallel:\n    robot1: pick_and_place" + parens + "\nend\n").substr(0, 8),
      "line 3: ");
  // Binary garbage: control bytes, NUL, invalid UTF-8; valid UTF-8 in comments is fine.
  EXPECT_EQ(error_of("plan:\n  parallel:\n    robot1: st\0ay()\nend\n"s),
            "line 3: non-printable byte 0x00 at column 15");
  EXPECT_EQ(error_of("plan:\n\x1b[31mparallel:\nend\n"),
            "line 2: non-printable byte 0x1B at column 1");
  EXPECT_EQ(error_of("plan:\n  parallel: \xff\xfe\nend\n"),
            "line 2: invalid UTF-8 byte 0xFF at column 13");
  EXPECT_EQ(error_of("plan:\n# caf\xc3\xa9 \xe2\x86\x92 ok\nend\n"), "<parsed>");
  EXPECT_EQ(error_of("plan:\n# \xc0\xaf\nend\n"), "line 2: invalid UTF-8 sequence at column 3");
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 200; ++trial) {
    std::string garbage = trial % 2 ? "plan:\n  parallel:\n    robot1: " : "";
    const int length = 1 + trial * 37 % 3000;
    for (int i = 0; i < length; ++i) garbage += static_cast<char>(byte(rng));
    auto plan = parse_plan_language(garbage, env_a());
    if (!plan) {
      EXPECT_EQ(plan.error().message.rfind("line ", 0), 0u) << plan.error().message;
    }
  }
}

}  // namespace
}  // namespace lipbench
