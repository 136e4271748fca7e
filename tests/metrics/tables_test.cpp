// Tables II–V from outcomes: aggregation per cell against hand-computed values, method order and
// names, independence of the order trials finished in, the paper's transcribed values, and the
// rendered tables (Markdown, CSV, LaTeX, JSON, HTML) against golden files (set
// LIPBENCH_UPDATE_GOLDEN=1 to rewrite them).

#include "metrics/tables.h"
#include "report/tables_html.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace lipbench {
namespace {

TrialOutcome outcome(const std::string& trial, const std::string& planner, bool success,
                     int min_steps, int steps, double time_s, const std::string& failure = "goal") {
  TrialOutcome o;
  o.key = {trial, planner, 0};
  o.parts = *split_trial_id(trial);
  o.success = success;
  o.failure_kind = success ? "" : failure;
  o.min_steps = min_steps;
  o.steps = steps;
  o.process_time_s = time_s;
  o.llm_time_s = time_s * 0.9;
  o.planner_time_s = time_s * 0.1;
  o.llm_time_source = "modelled";
  o.llm_calls = steps * 3;
  o.tokens_in = 1000 * steps;
  o.tokens_out = 20 * steps;
  o.cache_hits = steps;
  o.makespan_s = 12.5 * steps;
  o.mode = "sync";
  const std::map<std::string, std::string> names{
      {"lip-llm", "LiP-LLM"}, {"roco", "RoCo"}, {"smart-llm", "SMART-LLM"}};
  if (auto it = names.find(planner); it != names.end()) o.planner_name = it->second;
  return o;
}

/// A fixed synthetic run: Experiment 1 (A, B; G1, G2; C1, C2) and Experiment 2 (C; L1, L3; C1)
/// for the three paper methods and a plugin; RoCo never succeeds on L3.
std::vector<TrialOutcome> synthetic_run() {
  std::vector<TrialOutcome> out;
  const std::vector<std::string> planners = {"smart-llm", "zeta-plugin", "roco", "lip-llm"};
  int n = 0;
  for (const std::string env : {"A", "B"}) {
    for (const std::string group : {"G1", "G2"}) {
      for (int i = 1; i <= 3; ++i) {
        for (const std::string c : {"C1", "C2"}) {
          const std::string id = "exp1:" + env + ":" + group + "-0" + std::to_string(i) + ":" + c;
          for (const auto& p : planners) {
            ++n;
            const int l = 2 + n % 3;
            const bool ok = (n * 7 + static_cast<int>(p.size())) % 5 < 3;
            out.push_back(
                outcome(id, p, ok, l, l + n % 2, 10.0 + n % 11 * 1.7, n % 2 ? "goal" : "skill"));
          }
        }
      }
    }
  }
  for (const std::string level : {"L1", "L3"}) {
    for (int i = 1; i <= 3; ++i) {
      const std::string id = "exp2:C:E2-0" + std::to_string(i) + ":" + level + ":C1";
      for (const auto& p : planners) {
        ++n;
        const bool ok = p != "roco" || level == "L1";
        out.push_back(
            outcome(id, p, ok && n % 4 != 0, 4, 4 + n % 3, 40.0 + n % 7 * 3.1, "collision"));
      }
    }
  }
  return out;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

PaperTables shipped_paper() {
  auto paper = PaperTables::load(std::string(LIPBENCH_SOURCE_DIR) + "/results/paper/tables.json");
  if (!paper) throw std::runtime_error(paper.error().message);
  return std::move(*paper);
}

TEST(Methods, PaperOrderThenOthersByName) {
  EXPECT_EQ(order_methods({"zeta", "smart-llm", "lip-llm", "alpha"}),
            (std::vector<std::string>{"lip-llm", "smart-llm", "alpha", "zeta"}));
}

TEST(Methods, AreShownByTheNameTheirRecordsCarryElseByTheirRow) {
  auto outcome = [](const std::string& planner, const std::string& name) {
    nlohmann::json record = {{"trial", "exp1:A:G1-01:C1"},
                             {"planner", planner},
                             {"success", true},
                             {"steps", 2},
                             {"min_steps", 2},
                             {"process_time_s", 1.0}};
    if (!name.empty()) record["planner_name"] = name;
    auto o = parse_outcome(record);
    if (!o) throw std::runtime_error(o.error().message);
    return *o;
  };
  const std::vector<TrialOutcome> outcomes{outcome("lip-llm", "LiP-LLM"),
                                           outcome("mine@fast", "Mine@fast"), outcome("old", "")};
  const MethodNames names(outcomes);
  EXPECT_EQ(names("lip-llm"), "LiP-LLM");
  EXPECT_EQ(names("mine@fast"), "Mine@fast");
  EXPECT_EQ(names("old"), "old");  // a record written before planner_name existed
  EXPECT_EQ(names("absent"), "absent");
  const auto tables = build_tables(outcomes, paper_table_specs());
  ASSERT_FALSE(tables.empty());
  EXPECT_EQ(tables.front().method_names("mine@fast"), "Mine@fast");
  EXPECT_NE(render_markdown(tables).find("| Mine@fast |"), std::string::npos);
}

TEST(Format, AsThePaperPrints) {
  EXPECT_EQ(format_rate(0.925), "0.93");
  EXPECT_EQ(format_rate(0.0), "0.00");
  EXPECT_EQ(format_time(21.0), "21.0");
  EXPECT_EQ(format_time(117.2), "117");
  EXPECT_EQ(format_time(8.423), "8.42");
  EXPECT_EQ(format_time(99.96), "100");
  EXPECT_EQ(format_time(9.996), "10.0");
}

TEST(BuildTables, ACellMatchesHandComputedValues) {
  const std::vector<TrialOutcome> outcomes = {
      outcome("exp1:A:G1-01:C1", "lip-llm", true, 2, 2, 10.0),
      outcome("exp1:A:G1-02:C2", "lip-llm", true, 2, 4, 20.0),
      outcome("exp1:A:G1-03:C3", "lip-llm", false, 3, 5, 100.0, "goal"),
      outcome("exp1:A:G1-04:C1", "lip-llm", false, 2, 1, 50.0, "collision"),
  };
  const auto tables = build_tables(outcomes, paper_table_specs());
  ASSERT_EQ(tables.size(), 2u);  // II and III: no Experiment 2 trial
  EXPECT_EQ(tables[0].spec.id, "II");
  const CellStats* s = tables[0].find("G1", "lip-llm", "A");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->trials, 4u);
  EXPECT_EQ(s->successes, 2u);
  EXPECT_DOUBLE_EQ(s->success_rate, 0.5);
  // Equation (4): (2/2 + 2/4 + 0 + 0) / 4.
  EXPECT_DOUBLE_EQ(s->spl, 0.375);
  // Process time over the successful trials only, as the paper.
  ASSERT_TRUE(s->process_time_s);
  EXPECT_DOUBLE_EQ(*s->process_time_s, 15.0);
  const Interval w = wilson_interval(2, 4);
  EXPECT_DOUBLE_EQ(s->success_rate_ci.lower, w.lower);
  EXPECT_DOUBLE_EQ(s->success_rate_ci.upper, w.upper);
  EXPECT_EQ(s->failures.at("goal"), 1u);
  EXPECT_EQ(s->failures.at("collision"), 1u);
  EXPECT_DOUBLE_EQ(s->llm_calls, (6 + 12 + 15 + 3) / 4.0);
  ASSERT_TRUE(s->cache_hit_rate);
  EXPECT_DOUBLE_EQ(*s->cache_hit_rate, 1.0 / 3);
  // Table III: one row per constraint present.
  EXPECT_EQ(tables[1].rows, (std::vector<std::string>{"C1", "C2", "C3"}));
  EXPECT_DOUBLE_EQ(tables[1].find("C1", "lip-llm", "A")->success_rate, 0.5);
}

TEST(ExperimentTables, PaperExperimentsKeepTablesTwoToFive) {
  const auto specs = experiment_table_specs(
      {{"exp1", "", {"G1"}, {"A"}, {"C1"}, {}}, {"exp2", "", {"E2"}, {"C"}, {"C1"}, {"L1"}}});
  const auto paper = paper_table_specs();
  ASSERT_EQ(specs.size(), paper.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EXPECT_EQ(specs[i].id, paper[i].id);
    EXPECT_EQ(specs[i].rows, paper[i].rows);
  }
}

TEST(ExperimentTables, AUserExperimentGetsGroupConstraintAndLevelTables) {
  const ExperimentLayout mine{"mine", "Shelf study", {"S1", "S2"},
                              {"A"},  {"C1", "C3"},  {"L1", "L2"}};
  const auto specs = experiment_table_specs({mine, {"flat", "", {"F1"}, {"B"}, {"C2"}, {}}});
  ASSERT_EQ(specs.size(), 5u);  // mine: group, constraint, level; flat: group, constraint
  EXPECT_EQ(specs[0].id, "mine-group");
  EXPECT_EQ(specs[0].title, "Shelf study: results for each instruction group");
  EXPECT_EQ(specs[0].rows, (std::vector<std::string>{"S1", "S2"}));
  EXPECT_EQ(specs[1].dimension, TableDimension::constraint);
  EXPECT_EQ(specs[1].rows, (std::vector<std::string>{"C1", "C3"}));
  EXPECT_EQ(specs[2].id, "mine-level");
  EXPECT_EQ(specs[3].id, "flat-group");
  EXPECT_EQ(specs[3].title, "Experiment flat: results for each instruction group");
  EXPECT_EQ(specs[4].id, "flat-constraint");

  std::vector<TrialOutcome> outcomes = {
      outcome("mine:A:S1-01:L1:C1", "lip-llm", true, 2, 2, 10.0),
      outcome("mine:A:S2-01:L2:C3", "lip-llm", false, 2, 3, 10.0),
      outcome("mine:A:S2-02:L2:C3", "lip-llm", true, 2, 4, 30.0),
  };
  const auto tables = build_tables(outcomes, specs);
  ASSERT_EQ(tables.size(), 3u);  // flat has no trial
  EXPECT_EQ(tables[0].find("S1", "lip-llm", "A")->successes, 1u);
  EXPECT_DOUBLE_EQ(tables[1].find("C3", "lip-llm", "A")->success_rate, 0.5);
  const CellStats* l2 = tables[2].find("L2", "lip-llm", "A");
  ASSERT_NE(l2, nullptr);
  EXPECT_DOUBLE_EQ(l2->spl, 0.25);  // (0 + 2/4) / 2
  const std::string md = render_markdown(tables);
  EXPECT_NE(md.find("Shelf study: results for each instruction level"), std::string::npos) << md;
}

TEST(BuildTables, NoSuccessMeansNoTime) {
  const std::vector<TrialOutcome> outcomes = {
      outcome("exp2:C:E2-01:L3:C1", "roco", false, 4, 9, 80.0),
      outcome("exp2:C:E2-02:L3:C1", "roco", false, 4, 9, 90.0),
  };
  const auto tables = build_tables(outcomes, paper_table_specs());
  ASSERT_EQ(tables.size(), 2u);
  EXPECT_EQ(tables[0].spec.id, "IV");
  const CellStats* s = tables[0].find("L3", "roco", "C");
  ASSERT_NE(s, nullptr);
  EXPECT_FALSE(s->process_time_s);
  EXPECT_EQ(s->spl, 0.0);
  const std::string md = render_markdown(tables);
  EXPECT_NE(md.find("| L3 | RoCo | 0.00 | 0.00 | - |"), std::string::npos) << md;
}

TEST(BuildTables, DoesNotDependOnTheOrderTrialsFinishedIn) {
  std::vector<TrialOutcome> outcomes = synthetic_run();
  const std::string expected = tables_to_json(build_tables(outcomes, paper_table_specs())).dump();
  std::mt19937 rng(3);
  std::shuffle(outcomes.begin(), outcomes.end(), rng);
  EXPECT_EQ(tables_to_json(build_tables(outcomes, paper_table_specs())).dump(), expected);
}

TEST(BuildTables, DoesNotDependOnTheNumberOfThreads) {
  const std::vector<TrialOutcome> outcomes = synthetic_run();
  const std::string expected = tables_to_json(build_tables(outcomes, paper_table_specs())).dump();
  for (unsigned threads : {2u, 3u, 64u}) {
    EXPECT_EQ(tables_to_json(build_tables(outcomes, paper_table_specs(), {}, threads)).dump(),
              expected)
        << threads << " threads";
  }
}

TEST(PaperTables, TheShippedTranscriptionHasEveryCell) {
  const PaperTables paper = shipped_paper();
  EXPECT_EQ(paper.size(), 4u * 3 * 2 + 3u * 3 * 2 + 3u * 3 + 3u * 3);
  const PaperCell* g1 = paper.find("II", "G1", "lip-llm", "A");
  ASSERT_NE(g1, nullptr);
  EXPECT_DOUBLE_EQ(*g1->success_rate, 0.93);
  EXPECT_DOUBLE_EQ(*g1->spl, 0.89);
  EXPECT_DOUBLE_EQ(*g1->time_s, 21.0);
  EXPECT_DOUBLE_EQ(*paper.find("II", "G2", "roco", "B")->time_s, 117);
  EXPECT_DOUBLE_EQ(*paper.find("III", "C2", "smart-llm", "B")->spl, 0.18);
  const PaperCell* l3 = paper.find("IV", "L3", "roco", "C");
  ASSERT_NE(l3, nullptr);
  EXPECT_DOUBLE_EQ(*l3->success_rate, 0.0);
  EXPECT_FALSE(l3->time_s);  // "-" in the paper
  EXPECT_DOUBLE_EQ(*paper.find("V", "C3", "roco", "C")->time_s, 85.5);
  EXPECT_EQ(paper.find("II", "G1", "zeta-plugin", "A"), nullptr);
}

TEST(PaperTables, ErrorsNameTheField) {
  auto bad = PaperTables::parse(
      nlohmann::json::parse(
          R"({"tables": {"II": {"rows": {"G1": {"roco": {"A": {"success_rate": "x", "spl": 0,
          "time_s": 1}}}}}}})"),
      "paper.json");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("paper.json: tables.II.rows.G1.roco.A.success_rate"),
            std::string::npos)
      << bad.error().message;
}

TEST(Render, MatchesTheGoldenFiles) {
  const PaperTables paper = shipped_paper();
  const auto tables = build_tables(synthetic_run(), paper_table_specs());
  RenderOptions options;
  options.paper = &paper;
  options.preamble = "Synthetic outcomes of the metrics tests.";
  const std::filesystem::path golden = std::string(LIPBENCH_SOURCE_DIR) + "/tests/metrics/golden";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"tables.md", render_markdown(tables, options)},
      {"tables.csv", render_csv(tables, options)},
      {"tables.tex", render_latex(tables, options)},
      {"tables.json", tables_to_json(tables, options).dump(2) + "\n"},
      {"tables.html", render_html(tables, options)},
  };
  const char* update = std::getenv("LIPBENCH_UPDATE_GOLDEN");
  for (const auto& [name, text] : files) {
    if (update && std::string(update) == "1")
      std::ofstream(golden / name, std::ios::binary) << text;
    EXPECT_EQ(text, read_text(golden / name))
        << "golden file " << name << " differs (LIPBENCH_UPDATE_GOLDEN=1 rewrites it)";
  }
}

TEST(Render, WithoutThePaperThereAreNoPaperColumns) {
  const auto tables = build_tables(synthetic_run(), paper_table_specs());
  const std::string csv = render_csv(tables);
  EXPECT_EQ(csv.find("paper_"), std::string::npos);
  EXPECT_EQ(render_markdown(tables).find("paper's value"), std::string::npos);
  EXPECT_FALSE(tables_to_json(tables)["tables"][0]["cells"][0].contains("paper"));
}

TEST(Render, HtmlHasOneTablePerTableAndEscapesNames) {
  std::vector<TrialOutcome> outcomes = synthetic_run();
  for (auto& o : outcomes) {
    if (o.key.planner == "zeta-plugin") o.key.planner = "zeta<b>&plugin";
  }
  const auto tables = build_tables(outcomes, paper_table_specs());
  const PaperTables paper = shipped_paper();
  RenderOptions options;
  options.paper = &paper;
  const std::string html = render_html(tables, options);
  std::size_t count = 0;
  for (auto at = html.find("<table class=\"results\">"); at != std::string::npos;
       at = html.find("<table class=\"results\">", at + 1)) {
    ++count;
  }
  EXPECT_EQ(count, tables.size());
  EXPECT_NE(html.find("zeta&lt;b&gt;&amp;plugin"), std::string::npos);
  EXPECT_EQ(html.find("zeta<b>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num best\""), std::string::npos);
  EXPECT_NE(html.find("<span class=\"paper\">"), std::string::npos);
  EXPECT_EQ(render_html(tables).find("<span class=\"paper\">"), std::string::npos);
}

TEST(Render, MethodsAppearInPaperOrderWithThePluginLast) {
  const auto tables = build_tables(synthetic_run(), paper_table_specs());
  EXPECT_EQ(tables[0].methods,
            (std::vector<std::string>{"lip-llm", "roco", "smart-llm", "zeta-plugin"}));
  const std::string md = render_markdown(tables);
  const auto lip = md.find("| LiP-LLM |"), roco = md.find("| RoCo |"),
             smart = md.find("| SMART-LLM |"), zeta = md.find("| zeta-plugin |");
  EXPECT_LT(lip, roco);
  EXPECT_LT(roco, smart);
  EXPECT_LT(smart, zeta);
}

}  // namespace
}  // namespace lipbench
