// Charts of a run: one bar per method and cell in each panel with its interval whisker, the
// paper's value where it has one, the failures stacked by kind, and well-formed XML.

#include "report/charts.h"

#include <gtest/gtest.h>

#include "tests/report/report_test_support.h"

namespace lipbench::report {
namespace {

using testing::parse_xml;

TrialOutcome outcome(const std::string& trial, const std::string& planner, bool success,
                     const std::string& kind = "") {
  TrialOutcome o;
  o.key = {trial, planner, 0};
  o.parts = *split_trial_id(trial);
  o.success = success;
  o.failure_kind = success ? "" : kind;
  o.min_steps = 2;
  o.steps = 2;
  o.mode = "sync";
  return o;
}

TEST(TableBarChart, OneBarWithAnIntervalPerMethodAndCellInEachPanel) {
  std::vector<TrialOutcome> outcomes;
  for (const std::string group : {"G1", "G2"}) {
    for (int i = 1; i <= 4; ++i) {
      const std::string id = "exp1:A:" + group + "-0" + std::to_string(i) + ":C1";
      outcomes.push_back(outcome(id, "lip-llm", i != 4, "goal"));
      outcomes.push_back(outcome(id, "my<plugin>", i % 2 == 0, "skill"));
    }
  }
  const auto tables = build_tables(outcomes, paper_table_specs());
  ASSERT_FALSE(tables.empty());
  const Table& table_ii = tables.front();
  ASSERT_EQ(table_ii.spec.id, "II");
  auto paper = PaperTables::load(std::string(LIPBENCH_SOURCE_DIR) + "/results/paper/tables.json");
  ASSERT_TRUE(paper) << paper.error().message;

  const auto summary = parse_xml(table_bar_chart(table_ii, &*paper), "chart.svg");
  ASSERT_TRUE(summary.ok) << summary.error;
  EXPECT_EQ(summary.find("svg", "bar-chart").size(), 1u);
  // 2 panels x 2 groups x 2 methods.
  const auto bars = summary.find("g", "metric-bar");
  EXPECT_EQ(bars.size(), 8u);
  EXPECT_EQ(summary.find("g", "interval").size(), 8u);
  // The paper has LiP-LLM on G1 and G2 of Environment A, not the plugin.
  EXPECT_EQ(summary.find("g", "paper-value").size(), 4u);

  const auto without = parse_xml(table_bar_chart(table_ii, nullptr));
  EXPECT_TRUE(without.find("g", "paper-value").empty());
}

TEST(FailureChart, OneSegmentPerPlannerAndKind) {
  const FailureCounts failures = {{"roco", {{"goal", 3}, {"skill", 1}}},
                                  {"lip-llm", {{"goal", 1}}}};
  const std::map<std::string, std::size_t> trials = {
      {"roco", 10}, {"lip-llm", 10}, {"smart-llm", 10}};
  const auto summary = parse_xml(failure_chart(failures, trials, MethodNames{}));
  ASSERT_TRUE(summary.ok) << summary.error;
  const auto segments = summary.find("g", "failure-kind");
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_EQ(segments[0].data.value("data-planner", ""), "lip-llm");  // paper order
  EXPECT_EQ(segments[1].data.value("data-kind", ""), "goal");
}

TEST(MethodColour, PaperMethodsKeepTheirColours) {
  EXPECT_EQ(method_colour("lip-llm", {}), "#1f77b4");
  EXPECT_NE(method_colour("a", {"a", "b"}), method_colour("b", {"a", "b"}));
}

}  // namespace
}  // namespace lipbench::report
