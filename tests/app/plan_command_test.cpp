// `lipbench plan` run as a program: the README's form (no cache unless asked for), the text
// printer for every event of every built-in planner, and a generic line for a plugin's events.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "program_support.h"

namespace lipbench::test {
namespace {

namespace fs = std::filesystem;

class PlanCommand : public ProgramTest {};

TEST_F(PlanCommand, RunsAsTheReadmeWritesItWithoutACache) {
  const ProgramRun r = lipbench("plan --scenario exp1:A:G1-01:C1 --planner lip-llm");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("--cache"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("Skill list:\n  1. "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Result: success"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(root_) || !fs::exists(root_ / "cache.sqlite"));
}

TEST_F(PlanCommand, AsksForACacheFileOnlyWhenACacheModeIsGiven) {
  const ProgramRun r =
      lipbench("plan --scenario exp1:A:G1-01:C1 --planner lip-llm --cache-mode replay");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.err.find("--cache-mode replay needs --cache FILE"), std::string::npos) << r.err;
  const fs::path cache = root_ / "c.sqlite";
  const ProgramRun cached =
      lipbench("plan --scenario exp1:A:G1-01:C1 --planner roco --cache " + cache.string());
  EXPECT_EQ(cached.exit_code, 0) << cached.err;
  EXPECT_TRUE(fs::exists(cache));
}

TEST_F(PlanCommand, PrintsEveryEventOfEveryBuiltInPlanner) {
  struct Expected {
    const char* planner;
    std::vector<std::string> lines;
  };
  const std::vector<Expected> expected = {
      {"lip-llm", {"Skill list:\n  1. ", "Dependencies (attempt 1):", "Step 1 allocation: "}},
      {"roco", {"Step 1 dialogue (attempt 1): "}},
      {"smart-llm",
       {"SMART-LLM decomposition (tokens ", "SMART-LLM coalition (tokens ",
        "SMART-LLM allocation (tokens ", "\nPlan:\n  group 1: ", "Step 1 group 1: "}},
      {"sequential", {"Skill list:\n", "Step 1 allocation: "}},
      {"oracle", {"Step 1 oracle round 1/"}},
  };
  for (const auto& e : expected) {
    const ProgramRun r =
        lipbench(std::string("plan --scenario exp1:A:G1-01:C1 --planner ") + e.planner);
    EXPECT_EQ(r.exit_code, 0) << e.planner << ": " << r.err;
    EXPECT_EQ(r.err, "") << e.planner;
    for (const auto& line : e.lines) {
      EXPECT_NE(r.out.find(line), std::string::npos) << e.planner << " lacks '" << line << "':\n"
                                                     << r.out;
    }
    // Every trace event is printed: one line starting with a known heading or "<event>: ".
    const ProgramRun json =
        lipbench(std::string("plan --json --scenario exp1:A:G1-01:C1 --planner ") + e.planner);
    ASSERT_EQ(json.exit_code, 0) << json.err;
    const auto record = nlohmann::json::parse(json.out);
    for (const auto& event : record["trace"]) {
      const std::string name = event.value("event", "");
      EXPECT_EQ(r.out.find("\n" + name + ": "), std::string::npos)
          << e.planner << ": built-in event '" << name << "' printed in the generic form";
    }
  }
}

TEST_F(PlanCommand, PrintsAPluginsEventsInTheGenericForm) {
  const ProgramRun r = lipbench("plan --scenario exp1:A:G1-01:C1 --planner test-idle --plugin " +
                                std::string(TEST_GOOD_PLUGIN));
  EXPECT_NE(r.out.find("test_note: step=1, why=finishes at once\n"), std::string::npos)
      << r.out << r.err;
  EXPECT_NE(r.out.find("Result: failure"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace lipbench::test
