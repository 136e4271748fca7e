#include "harness/plan.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "tests/harness/test_worlds.h"
#include "util/text_file.h"

namespace lipbench {
namespace {

std::string error_of(const std::string& text) {
  Environment env = testing::two_arm_table(true);
  auto plan = parse_plan(text, "plan.json", env);
  EXPECT_FALSE(plan) << text;
  return plan ? "" : plan.error().message;
}

TEST(PlanFile, ParsesStepsAndLeavesUnlistedRobotsOut) {
  Environment env = testing::two_arm_table(true);
  auto plan = parse_plan(
      R"j({"steps": [{"robot1": "pick_and_place(red block, middle)", "robot2": "stay()"},
                    {"mobile1": "transport(green block, shelf)"}]})j",
      "plan.json", env);
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_EQ(plan->steps.size(), 2u);
  EXPECT_EQ(plan->steps[0].at("robot1"), Skill::pick_and_place("red block", "middle"));
  EXPECT_EQ(plan->steps[1].size(), 1u);
}

TEST(PlanFile, BadFilesGiveOneErrorNamingTheFileAndField) {
  EXPECT_EQ(error_of("{\"steps\": [}").rfind("plan.json: not valid JSON", 0), 0u);
  EXPECT_EQ(error_of("[]"), "plan.json: expected a JSON object with \"steps\"");
  EXPECT_EQ(error_of("{}"), "plan.json: missing field \"steps\"");
  EXPECT_EQ(error_of(R"j({"steps": 3})j"), "plan.json: steps: expected an array of steps");
  EXPECT_EQ(error_of(R"j({"steps": [1]})j"),
            "plan.json: steps[0]: expected an object mapping robots to skills");
  EXPECT_EQ(error_of(R"j({"steps": [{}, {"robot7": "stay()"}]})j"),
            "plan.json: steps[1].robot7: unknown robot 'robot7' in environment test");
  EXPECT_EQ(error_of(R"j({"steps": [{"robot1": 5}]})j"),
            "plan.json: steps[0].robot1: expected a skill string");
  EXPECT_NE(error_of(R"j({"steps": [{"robot1": "fly(red block)"}]})j")
                .find("plan.json: steps[0].robot1: expected pick_and_place"),
            std::string::npos);
  EXPECT_EQ(error_of(R"j({"steps": [{"robot1": "pick_and_place(pink block, middle)"}]})j"),
            "plan.json: steps[0].robot1: unknown object 'pink block'");
}

TEST(PlanFile, AParsedDocumentGivesThePlanOrErrorOfItsText) {
  Environment env = testing::two_arm_table(true);
  for (const std::string text :
       {R"j({"steps": [{"robot1": "pick_and_place(red block, middle)", "robot2": "stay()"},
                       {"mobile1": "transport(green block, shelf)"}]})j",
        R"j([])j", R"j({})j", R"j({"steps": 3})j", R"j({"steps": [{"robot1": 5}]})j",
        R"j({"steps": [{}, {"robot7": "stay()"}]})j",
        R"j({"steps": [{"robot1": "pick_and_place(pink block, middle)"}]})j"}) {
    const auto from_text = parse_plan(text, "plan.json", env);
    const auto from_json = plan_from_json(nlohmann::json::parse(text), "plan.json", env);
    ASSERT_EQ(static_cast<bool>(from_text), static_cast<bool>(from_json)) << text;
    if (!from_text) {
      EXPECT_EQ(from_json.error().message, from_text.error().message);
      continue;
    }
    ASSERT_EQ(from_json->steps.size(), from_text->steps.size());
    for (std::size_t i = 0; i < from_text->steps.size(); ++i)
      EXPECT_EQ(from_json->steps[i], from_text->steps[i]) << text << " step " << i;
  }
}

TEST(PlanFile, MissingFileIsAnErrorNamingIt) {
  Environment env = testing::two_arm_table();
  auto plan = load_plan_file("/nonexistent/plan.json", env);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().message,
            "/nonexistent/plan.json: cannot open: No such file or directory (plan file)");
}

TEST(PlanFile, ADirectoryIsAnErrorNamingIt) {
  Environment env = testing::two_arm_table();
  const std::string directory = ::testing::TempDir();
  auto plan = load_plan_file(directory, env);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().message, directory + ": is a directory, not a file (plan file)");
}

TEST(ReadTextFile, StopsAtTheBoundOnEndlessAndLargeFiles) {
  auto endless = read_text_file("/dev/zero", 1 << 20);
  ASSERT_FALSE(endless);
  EXPECT_EQ(endless.error().message,
            "/dev/zero: larger than the limit of 1.0 MiB for an input file");
  const std::string large = ::testing::TempDir() + "/large.json";
  std::ofstream(large) << std::string((1 << 20) + 1, ' ');
  auto too_large = read_text_file(large, 1 << 20);
  ASSERT_FALSE(too_large);
  EXPECT_EQ(too_large.error().message,
            large + ": larger than the limit of 1.0 MiB for an input file");
  auto fits = read_text_file(large, 2 << 20);
  ASSERT_TRUE(fits) << fits.error().message;
  EXPECT_EQ(fits->size(), (1u << 20) + 1);
}

TEST(PlanFile, OverflowingNumbersAreErrorsNamingTheFile) {
  Environment env = testing::two_arm_table();
  auto plan = parse_plan(R"({"steps": [{"robot1": 1e999}]})", "plan.json", env);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().message.rfind("plan.json: not valid JSON: ", 0), 0u)
      << plan.error().message;
  EXPECT_NE(plan.error().message.find("number overflow"), std::string::npos);
}

TEST(PlanFile, ExecutionJsonHasTheDocumentedFields) {
  Environment env = testing::two_arm_table();
  Plan plan{{{{"robot1", Skill::pick_and_place("red block", "middle")}}}};
  auto result = execute_plan(env, testing::corners_state(env), plan, ExecutionMode::sync);
  auto j = execution_to_json(env, result);
  for (const char* field :
       {"success", "failure", "steps", "makespan_s", "timeline", "final_state"}) {
    EXPECT_TRUE(j.contains(field)) << field;
  }
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_TRUE(j["failure"].is_null());
  EXPECT_EQ(j["final_state"]["objects"]["red block"], "on living room table, middle");
  EXPECT_EQ(j["timeline"][0]["skill"], "pick_and_place(red block, middle)");
}

}  // namespace
}  // namespace lipbench
