// The HTML pages: report.html of a run (the tables beside the paper's, a chart per table, the
// failures by planner, one row per trial record linking to the record's page under trials/ with
// instruction, LLM call summary, graph and Gantt chart) and trial.html of one trial. Both pages are
// polyglot: they parse as XML too, which the tests use to count what they hold.

#include "report/html_report.h"

#include <gtest/gtest.h>

#include "tests/report/report_test_support.h"

namespace lipbench::report {
namespace {

using testing::lip_llm_record;
using testing::parse_xml;
using testing::roco_record;

/// Three records: RoCo and LiP-LLM on G1-01, RoCo on G2-03.
std::vector<nlohmann::json> sample_records() {
  nlohmann::json third = roco_record();
  third["trial"] = "exp1:A:G2-03:C2";
  return {roco_record(), lip_llm_record(), third};
}

/// The instruction of G1-01 (G2-03 is not in this catalog).
std::map<std::string, TrialContext> sample_contexts() {
  return {{"exp1:A:G1-01:C1",
           {"Put the <yellow> block on the red block & more", {"robot1", "robot2"}}}};
}

RunReportInput sample_run(const PaperTables* paper,
                          const std::vector<nlohmann::json>& records = sample_records()) {
  RunReportInput input;
  input.title = "/runs/sample";
  input.description = "3 trial records; methods: LiP-LLM, RoCo.";
  input.trials = summarize_trials(records);
  input.paper = paper;
  return input;
}

TEST(RunReport, HoldsTablesChartsFailuresAndARowPerTrial) {
  auto paper = PaperTables::load(std::string(LIPBENCH_SOURCE_DIR) + "/results/paper/tables.json");
  ASSERT_TRUE(paper) << paper.error().message;
  const std::string html = run_report_html(sample_run(&*paper));
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  const auto page = parse_xml(html, "report.html");
  ASSERT_TRUE(page.ok) << page.error;
  EXPECT_EQ(page.root, "html");
  // Tables II and III (Experiment 1 only), each with its chart.
  EXPECT_EQ(page.find("table", "results").size(), 2u);
  EXPECT_EQ(page.find("svg", "bar-chart").size(), 2u);
  EXPECT_FALSE(page.find("span", "paper").empty());
  EXPECT_EQ(page.find("svg", "failure-chart").size(), 1u);
  EXPECT_EQ(page.find("table", "failures").size(), 1u);
  EXPECT_EQ(page.find("table", "failure-reasons").size(), 1u);  // only LiP-LLM failed
  // One row per record linking to its page; the detail is not on this page.
  const auto trials = page.find("tr", "trial");
  ASSERT_EQ(trials.size(), 3u);
  EXPECT_EQ(trials[0].data.value("data-planner", ""), "lip-llm");  // ordered by trial, planner
  EXPECT_EQ(trials[1].data.value("data-planner", ""), "roco");
  EXPECT_EQ(trials[2].data.value("data-trial", ""), "exp1:A:G2-03:C2");
  EXPECT_NE(html.find("href=\"trials/exp1_A_G1-01_C1--lip-llm.html\""), std::string::npos);
  EXPECT_NE(html.find("href=\"trials/exp1_A_G2-03_C2--roco.html\""), std::string::npos);
  EXPECT_TRUE(page.find("svg", "gantt").empty());
  EXPECT_NE(html.find("<footer id=\"report-end\">"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // no other URL
}

TEST(RunReport, WritesAPagePerTrialWithItsSummaryGraphAndGanttChart) {
  const auto dir = testing::test_dir();
  std::filesystem::create_directories(dir / "trials");
  testing::write_file(dir / "trials" / "stale.html", "from an earlier run");
  reset_trial_pages(dir);
  EXPECT_FALSE(std::filesystem::exists(dir / "trials" / "stale.html"));
  write_trial_pages(dir, sample_records(), sample_contexts(), 2);
  write_run_report(dir, sample_run(nullptr));
  const auto report = testing::parse_xml_file(dir / "report.html");
  ASSERT_TRUE(report.ok) << report.error;
  EXPECT_EQ(report.find("tr", "trial").size(), 3u);
  std::size_t pages = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "trials")) {
    ++pages;
    const auto page = testing::parse_xml_file(entry.path());
    ASSERT_TRUE(page.ok) << entry.path() << ": " << page.error;
    EXPECT_EQ(page.find("section", "trial").size(), 1u);
    EXPECT_EQ(page.find("table", "llm-summary").size(), 1u);
    EXPECT_EQ(page.find("svg", "dependency-graph").size(), 1u);
    EXPECT_EQ(page.find("svg", "gantt").size(), 1u);
    EXPECT_NE(testing::read_file(entry.path()).find("href=\"../report.html\""), std::string::npos);
  }
  EXPECT_EQ(pages, 3u);
  const std::string lip = testing::read_file(dir / "trials" / "exp1_A_G1-01_C1--lip-llm.html");
  EXPECT_NE(lip.find("Put the &lt;yellow&gt; block on the red block &amp; more"),
            std::string::npos);
  EXPECT_NE(lip.find("7 (1 generate, 6 score)"), std::string::npos);
  EXPECT_NE(lip.find("3 of 7"), std::string::npos);  // cache hits
  const std::string third = testing::read_file(dir / "trials" / "exp1_A_G2-03_C2--roco.html");
  EXPECT_NE(third.find("not in the scenario catalog"), std::string::npos);
}

TEST(RunReport, TrialPagePathsAreFileNamesOfTheKey) {
  EXPECT_EQ(trial_page_path({"exp1:A:G1-01:C1", "lip-llm", 0}),
            "trials/exp1_A_G1-01_C1--lip-llm.html");
  EXPECT_EQ(trial_page_path({"exp2:C:E2-03:L1", "roco", 2}),
            "trials/exp2_C_E2-03_L1--roco--2.html");
  EXPECT_EQ(trial_page_path({"a/b c", "x", 0}), "trials/a_b_c--x.html");
}

TEST(RunReport, WithoutThePaperItSaysSo) {
  const std::string html = run_report_html(sample_run(nullptr));
  const auto page = parse_xml(html);
  ASSERT_TRUE(page.ok) << page.error;
  EXPECT_TRUE(page.find("span", "paper").empty());
  EXPECT_NE(html.find("The paper's values are not shown"), std::string::npos);
}

TEST(RunReport, ABrokenRecordGetsASectionNamingTheProblem) {
  std::vector<nlohmann::json> records = sample_records();
  records[1]["timeline"] = {{{"robot", "robot1"}}};
  const std::string html = run_report_html(sample_run(nullptr, records));
  const auto page = parse_xml(html);
  ASSERT_TRUE(page.ok) << page.error;
  EXPECT_EQ(page.find("tr", "invalid").size(), 1u);
  EXPECT_NE(html.find("timeline[0]"), std::string::npos);
}

TEST(TrialSummary, KeepsWhatTheReportShowsWithoutTimelineTraceOrFinalState) {
  const nlohmann::json record = lip_llm_record();
  const TrialSummary summary = summarize_trial(record);
  ASSERT_TRUE(summary.view) << summary.view.error().message;
  const auto full = parse_trial_view(record);
  ASSERT_TRUE(full) << full.error().message;
  EXPECT_FALSE(full->timeline.empty());
  EXPECT_EQ(summary.key, full->outcome.key);
  EXPECT_EQ(summary.view->failure, full->failure);
  EXPECT_EQ(summary.view->spl, full->spl);
  EXPECT_EQ(summary.view->outcome.steps, full->outcome.steps);
  EXPECT_TRUE(summary.view->timeline.empty());
  EXPECT_TRUE(summary.view->trace.is_null());
  EXPECT_TRUE(summary.view->objects.empty());
  EXPECT_EQ(summary.outcome(), &summary.view->outcome);
  EXPECT_EQ(summary.llm_error_kind, "unknown");
}

TEST(TrialSummary, ARecordWithABrokenTimelineStillHasItsOutcomeAndItsErrorKind) {
  nlohmann::json record = roco_record();
  record["timeline"] = {{{"robot", "robot1"}}};
  record["llm_error"] = {{"kind", "timeout"}, {"message", "no answer"}};
  const TrialSummary summary = summarize_trial(record);
  EXPECT_FALSE(summary.view);
  ASSERT_NE(summary.outcome(), nullptr);
  EXPECT_EQ(summary.outcome()->key.planner, "roco");
  EXPECT_EQ(summary.key, summary.outcome()->key);
  EXPECT_EQ(summary.llm_error_kind, "timeout");
  nlohmann::json keyless = record;
  keyless.erase("trial");
  EXPECT_EQ(summarize_trial(keyless).outcome(), nullptr);
}

TEST(TrialSummary, AnErrorKindThatIsNotAStringIsUnknownNotAnException) {
  nlohmann::json record = roco_record();
  record["llm_error"] = {{"kind", 7}, {"message", "no answer"}};
  const TrialSummary summary = summarize_trial(record);  // threw nlohmann's type_error before
  EXPECT_EQ(summary.llm_error_kind, "unknown");
  ASSERT_NE(summary.outcome(), nullptr);
  EXPECT_EQ(summary.outcome()->key.planner, "roco");
}

TEST(TrialPage, ShowsOneTrialWithItsPictures) {
  auto view = parse_trial_view(lip_llm_record());
  ASSERT_TRUE(view) << view.error().message;
  const TrialContext context{"Stack the blocks", {"robot1", "robot2"}};
  const std::string html = trial_page(*view, &context, trial_pictures(*view, &context));
  const auto page = parse_xml(html, "trial.html");
  ASSERT_TRUE(page.ok) << page.error;
  EXPECT_EQ(page.find("section", "trial").size(), 1u);
  EXPECT_EQ(page.find("svg", "dependency-graph").size(), 1u);
  EXPECT_EQ(page.find("svg", "gantt").size(), 1u);
  EXPECT_EQ(page.find("g", "lane").size(), 2u);
  EXPECT_NE(html.find("Stack the blocks"), std::string::npos);
  EXPECT_NE(html.find("failure (skill)"), std::string::npos);
}

TEST(TrialFiles, WritesTheDotTheSvgsAndThePage) {
  auto view = parse_trial_view(roco_record());
  ASSERT_TRUE(view) << view.error().message;
  const auto dir = testing::test_dir();
  write_trial_files(dir, *view, nullptr);
  for (const char* name : {"graph.dot", "graph.svg", "gantt.svg", "trial.html"}) {
    EXPECT_GT(std::filesystem::file_size(dir / name), 100u) << name;
  }
  EXPECT_TRUE(testing::parse_xml_file(dir / "graph.svg").ok);
  EXPECT_TRUE(testing::parse_xml_file(dir / "gantt.svg").ok);
  EXPECT_THROW(write_trial_files(dir / "missing" / "dir", *view, nullptr), std::runtime_error);
}

}  // namespace
}  // namespace lipbench::report
