// The program's pictures on real trials: `lipbench plan --out DIR` writes graph.dot, graph.svg,
// gantt.svg and trial.html beside trial.json, with one graph node per skill and one edge per
// dependency of the record, one Gantt lane per robot of the environment and one bar per executed
// skill; `lipbench report DIR` writes report.html with a row per record and the record's page
// under DIR/trials/.

#include <gtest/gtest.h>

#include <set>

#include "report/html_report.h"
#include "tests/report/report_test_support.h"

namespace lipbench::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::parse_xml_file;
using testing::read_file;
using testing::run_command;

const std::string kProgram = std::string(LIPBENCH_BINARY_DIR) + "/app/lipbench";
const std::string kTrial = "exp1:A:G1-01:C1";  // Environment A: robot1 and robot2

bool idle(const std::string& skill) { return skill == "stay()" || skill == "done()"; }

/// Runs `lipbench plan` for the trial with --out DIR and returns the record it wrote.
json plan_into(const fs::path& dir, const std::string& planner) {
  const auto run = run_command(kProgram + " plan --scenario " + kTrial + " --planner " + planner +
                               " --out '" + dir.string() + "' > /dev/null 2>&1");
  EXPECT_TRUE(run.status == 0 || run.status == 1) << "lipbench plan exited " << run.status;
  return json::parse(read_file(dir / "trial.json"));
}

std::size_t executed_skills(const json& record) {
  std::size_t n = 0;
  for (const auto& e : record["timeline"]) n += idle(e["skill"].get<std::string>()) ? 0 : 1;
  return n;
}

void expect_gantt_matches(const fs::path& dir, const json& record) {
  const auto gantt = parse_xml_file(dir / "gantt.svg");
  ASSERT_TRUE(gantt.ok) << gantt.error;
  std::vector<std::string> lanes;
  for (const auto& lane : gantt.find("g", "lane"))
    lanes.push_back(lane.data.value("data-robot", ""));
  EXPECT_EQ(lanes, (std::vector<std::string>{"robot1", "robot2"}));
  EXPECT_EQ(gantt.find("g", "bar").size(), executed_skills(record));
  EXPECT_GT(executed_skills(record), 0u);
}

TEST(PlanOut, LipLlmPicturesShowThePlannersGraph) {
  const fs::path dir = testing::test_dir();
  const json record = plan_into(dir, "lip-llm");
  for (const char* name : {"trial.json", "graph.dot", "graph.svg", "gantt.svg", "trial.html"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  std::size_t skills = 0, edges = 0;
  for (const auto& event : record["trace"]) {
    if (event.value("event", "") == "skill_list") {
      skills = 0;
      for (const auto& s : event["skills"]) skills += idle(s.get<std::string>()) ? 0 : 1;
    }
    if (event.value("event", "") == "dependencies") edges = event["edges"].size();
  }
  ASSERT_GT(skills, 0u) << "the LiP-LLM trace has no skill list";
  const auto graph = parse_xml_file(dir / "graph.svg");
  ASSERT_TRUE(graph.ok) << graph.error;
  EXPECT_EQ(graph.find("g", "node").size(), skills);
  EXPECT_EQ(graph.find("g", "edge").size(), edges);
  const std::string dot = read_file(dir / "graph.dot");
  EXPECT_EQ(dot.rfind("digraph ", 0), 0u);
  expect_gantt_matches(dir, record);
  const auto page = parse_xml_file(dir / "trial.html");
  ASSERT_TRUE(page.ok) << page.error;
  EXPECT_EQ(page.find("table", "llm-summary").size(), 1u);
}

TEST(PlanOut, RocoGraphIsDerivedFromItsTimeline) {
  const fs::path dir = testing::test_dir();
  const json record = plan_into(dir, "roco");
  const auto graph = parse_xml_file(dir / "graph.svg");
  ASSERT_TRUE(graph.ok) << graph.error;
  EXPECT_EQ(graph.find("g", "node").size(), executed_skills(record));
  expect_gantt_matches(dir, record);
}

TEST(ReportCommand, WritesReportHtmlWithARowAndAPagePerRecord) {
  const fs::path dir = testing::test_dir();
  std::string lines;
  for (const std::string planner : {"lip-llm", "smart-llm"}) {
    const auto run = run_command(kProgram + " plan --json --cache-mode off --scenario " + kTrial +
                                 " --planner " + planner + " 2>/dev/null");
    ASSERT_TRUE(run.status == 0 || run.status == 1) << planner << " exited " << run.status;
    lines += run.out;
  }
  testing::write_file(dir / "trials.jsonl", lines);
  const auto report = run_command(kProgram + " report '" + dir.string() + "' > /dev/null 2>&1");
  ASSERT_EQ(report.status, 0);
  const auto page = parse_xml_file(dir / "report.html");
  ASSERT_TRUE(page.ok) << page.error;
  EXPECT_EQ(page.find("tr", "trial").size(), 2u);
  EXPECT_EQ(page.find("table", "results").size(), 2u);  // Tables II and III
  for (const std::string planner : {"lip-llm", "smart-llm"}) {
    const auto trial = dir / trial_page_path({kTrial, planner, 0});
    const auto detail = parse_xml_file(trial);
    ASSERT_TRUE(detail.ok) << trial << ": " << detail.error;
    EXPECT_EQ(detail.find("svg", "gantt").size(), 1u);
    EXPECT_EQ(read_file(trial).find("not in the scenario catalog"), std::string::npos);
  }
}

}  // namespace
}  // namespace lipbench::report
