#include "report/html_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "report/charts.h"
#include "report/gantt.h"
#include "report/tables_html.h"
#include "report/trial_graph.h"
#include "util/parallel.h"
#include "util/text_file.h"
#include "util/xml.h"

namespace lipbench::report {

namespace {

constexpr const char* kCss = R"(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 1.5em auto; max-width: 1200px;
       padding: 0 1em; color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: .2em; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; }
h3 { margin-top: 1.5em; } section.trial > h2 { margin-top: .3em; }
nav a { margin-right: 1em; }
table { border-collapse: collapse; margin: .5em 0; font-size: .9em; }
th, td { border: 1px solid #ccc; padding: .25em .5em; vertical-align: top; }
thead th { background: #f0f3f6; }
td.num { text-align: right; white-space: nowrap; } td.best .ours { font-weight: bold; }
span.paper { color: #777; } span.diff { color: #777; font-size: .85em; }
p.table-note, p.note, figcaption { color: #555; font-size: .85em; }
figure { margin: .8em 0; } svg { max-width: 100%; height: auto; }
.ok { color: #1a7f37; } .fail { color: #b00000; }
details.trial, section.trial { border: 1px solid #ddd; border-radius: 4px; margin: .4em 0;
       padding: .3em .8em; }
details.trial > summary { cursor: pointer; font-family: "DejaVu Sans Mono", monospace;
       font-size: .9em; }
p.instruction { font-size: 1.05em; } p.instruction q { font-style: italic; }
table.llm-summary th { text-align: left; background: #f7f7f7; font-weight: normal; }
code, pre { font-family: "DejaVu Sans Mono", monospace; font-size: .9em; }
footer { margin-top: 3em; color: #777; font-size: .8em; border-top: 1px solid #ccc; }
)";

std::string esc(const std::string& s) { return xml_escape(s); }

std::string page_head(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n<title>" +
         esc(title) + "</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n";
}

std::string page_foot(const std::string& what) {
  return "<footer id=\"report-end\">" + esc(what) +
         " — written by lipbench; self-contained (inline CSS and SVG, no scripts).</footer>\n"
         "</body>\n</html>\n";
}

std::string result_text(const TrialView& t) {
  if (t.outcome.success) return "success";
  return "failure (" + (t.outcome.failure_kind.empty() ? "?" : t.outcome.failure_kind) +
         "): " + t.failure.value_or("");
}

std::string trial_heading(const TrialView& t) {
  const auto& o = t.outcome;
  return fmt::format("{} {} · {}{} · steps {} (min {}) · SPL {:.2f}", o.success ? "✓" : "✗",
                     o.key.trial, o.method_name(),
                     o.key.repeat ? fmt::format(" #{}", o.key.repeat) : "", o.steps, o.min_steps,
                     t.spl);
}

/// The LLM call summary and the trial's other numbers as a two-column table.
std::string summary_table(const TrialView& t) {
  const auto& o = t.outcome;
  const std::pair<std::string, std::string> rows[] = {
      {"LLM calls",
       fmt::format("{} ({} generate, {} score)", o.llm_calls, t.generate_calls, t.score_calls)},
      {"Tokens in / out", fmt::format("{} / {}", o.tokens_in, o.tokens_out)},
      {"Cache hits", fmt::format("{} of {}", o.cache_hits, o.llm_calls)},
      {"LLM time", fmt::format("{:.2f} s ({})", o.llm_time_s, o.llm_time_source)},
      {"Planner time", fmt::format("{:.3f} s", o.planner_time_s)},
      {"Process time", fmt::format("{:.2f} s", o.process_time_s)},
      {"Steps / minimal", fmt::format("{} / {}", o.steps, o.min_steps)},
      {"SPL term", fmt::format("{:.2f}", t.spl)},
      {"Makespan", fmt::format("{:.2f} s simulated ({} mode)", o.makespan_s, o.mode)},
  };
  std::string out = "<table class=\"llm-summary\">\n";
  for (const auto& [name, value] : rows) {
    out += "<tr><th>" + esc(name) + "</th><td>" + esc(value) + "</td></tr>\n";
  }
  return out + "</table>\n";
}

std::string trial_body(const TrialView& t, const TrialContext* context,
                       const TrialPictures& pictures) {
  std::string out;
  out += context ? "<p class=\"instruction\">Instruction: <q>" + esc(context->instruction) +
                       "</q></p>\n"
                 : "<p class=\"instruction note\">Instruction: not in the scenario catalog.</p>\n";
  out += "<p class=\"result " + std::string(t.outcome.success ? "ok" : "fail") +
         "\">Result: " + esc(result_text(t)) + "</p>\n";
  out += summary_table(t);
  out +=
      "<figure class=\"graph\"><figcaption>Dependency graph (nodes: skills with robot and "
      "step; dashed: not executed; red: failed)</figcaption>\n" +
      pictures.graph_svg + "</figure>\n";
  out +=
      "<figure class=\"gantt\"><figcaption>Gantt chart (one lane per robot; dashed grey: "
      "stay(); red: failed, with the reason below)</figcaption>\n" +
      pictures.gantt_svg + "</figure>\n";
  return out;
}

std::string percent(std::size_t part, std::size_t whole) {
  return whole ? fmt::format("{:.0f} %",
                             100.0 * static_cast<double>(part) / static_cast<double>(whole))
               : "-";
}

/// Failures by planner: the chart, a table of kinds, and each planner's most frequent reasons.
std::string failures_section(const std::vector<TrialView>& trials) {
  FailureCounts by_kind;
  std::map<std::string, std::size_t> totals;
  std::map<std::string, std::map<std::string, std::size_t>> reasons;
  std::set<std::string> kinds, planners;
  std::vector<TrialOutcome> outcomes;
  for (const auto& t : trials) outcomes.push_back(t.outcome);
  const MethodNames names(outcomes);
  for (const auto& t : trials) {
    const std::string& p = t.outcome.key.planner;
    planners.insert(p);
    ++totals[p];
    if (t.outcome.success) continue;
    const std::string kind = t.outcome.failure_kind.empty() ? "unknown" : t.outcome.failure_kind;
    ++by_kind[p][kind];
    kinds.insert(kind);
    ++reasons[p][t.failure.value_or("(no reason recorded)")];
  }
  std::string out = "<section id=\"failures\">\n<h2>Failures by planner</h2>\n";
  out += "<figure class=\"chart\">" + failure_chart(by_kind, totals, names) + "</figure>\n";
  out += "<table class=\"failures\">\n<thead><tr><th>Method</th><th>Trials</th><th>Failed</th>";
  for (const auto& k : kinds) out += "<th>" + esc(k) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  const std::vector<std::string> order = order_methods(planners);
  for (const auto& p : order) {
    std::size_t failed = 0;
    for (const auto& [k, n] : by_kind[p]) failed += n;
    out += "<tr><td>" + esc(names(p)) + "</td><td class=\"num\">" + std::to_string(totals[p]) +
           "</td><td class=\"num\">" + std::to_string(failed) + " (" + percent(failed, totals[p]) +
           ")</td>";
    for (const auto& k : kinds) {
      out +=
          "<td class=\"num\">" + std::to_string(by_kind[p].count(k) ? by_kind[p][k] : 0) + "</td>";
    }
    out += "</tr>\n";
  }
  out += "</tbody>\n</table>\n";
  for (const auto& p : order) {
    if (reasons[p].empty()) continue;
    std::vector<std::pair<std::size_t, std::string>> sorted;
    for (const auto& [reason, n] : reasons[p]) sorted.emplace_back(n, reason);
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    constexpr std::size_t kShown = 10;
    out += "<h3>" + esc(names(p)) + ": most frequent failure reasons</h3>\n" +
           "<table class=\"failure-reasons\">\n<thead><tr><th>Trials</th><th>Reason</th></tr>" +
           "</thead>\n<tbody>\n";
    for (std::size_t i = 0; i < std::min(kShown, sorted.size()); ++i) {
      out += "<tr><td class=\"num\">" + std::to_string(sorted[i].first) + "</td><td><code>" +
             esc(sorted[i].second) + "</code></td></tr>\n";
    }
    out += "</tbody>\n</table>\n";
    if (sorted.size() > kShown) {
      out += fmt::format("<p class=\"note\">and {} other reasons.</p>\n", sorted.size() - kShown);
    }
  }
  return out + "</section>\n";
}

/// The sections, each a <section id> with its heading.
std::string sections_html(const std::vector<PageSection>& sections) {
  std::string out;
  for (const auto& section : sections) {
    out += "<section id=\"" + esc(section.id) + "\">\n<h2>" + esc(section.heading) + "</h2>\n" +
           section.body + "</section>\n";
  }
  return out;
}

}  // namespace

TrialPictures trial_pictures(const TrialView& trial, const TrialContext* context) {
  const TrialGraph graph = trial_graph(trial);
  const std::string name = to_string(trial.outcome.key);
  TrialPictures pictures;
  pictures.graph_dot = graph_to_dot(graph, name);
  pictures.graph_svg = graph_to_svg(graph, "Dependency graph of " + name);
  pictures.gantt_svg =
      gantt_svg(gantt_input(trial, context ? context->robots : std::vector<std::string>{}));
  return pictures;
}

std::string trial_section(const TrialView& trial, const TrialContext* context,
                          const TrialPictures& pictures, bool collapsed) {
  const std::string heading = trial_heading(trial);
  const std::string status = trial.outcome.success ? "ok" : "fail";
  if (collapsed) {
    return "<details class=\"trial\"" + std::string(" data-trial=\"") +
           esc(trial.outcome.key.trial) + "\" data-planner=\"" + esc(trial.outcome.key.planner) +
           "\">\n<summary class=\"" + status + "\">" + esc(heading) + "</summary>\n" +
           trial_body(trial, context, pictures) + "</details>\n";
  }
  return "<section class=\"trial\" data-trial=\"" + esc(trial.outcome.key.trial) +
         "\" data-planner=\"" + esc(trial.outcome.key.planner) + "\">\n<h2 class=\"" + status +
         "\">" + esc(heading) + "</h2>\n" + trial_body(trial, context, pictures) + "</section>\n";
}

std::string trial_page(const TrialView& trial, const TrialContext* context,
                       const TrialPictures& pictures, const std::string& back_href) {
  const std::string name = to_string(trial.outcome.key);
  const std::string back = back_href.empty() ? ""
                                             : "<nav><a href=\"" + esc(back_href) +
                                                   "\">Back to the run report</a></nav>\n";
  return page_head("lipbench trial " + name) + "<header><h1>Trial " + esc(name) + "</h1>\n" + back +
         "</header>\n" + trial_section(trial, context, pictures, false) +
         page_foot((back_href.empty() ? "lipbench plan: " : "lipbench trial: ") + name);
}

std::string trial_page_path(const OutcomeKey& key) {
  auto safe = [](const std::string& text) {
    std::string out = text;
    for (char& c : out) {
      const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '-' || c == '.';
      if (!keep) c = '_';
    }
    return out;
  };
  std::string name = safe(key.trial) + "--" + safe(key.planner);
  if (key.repeat > 0) name += "--" + std::to_string(key.repeat);
  return "trials/" + name + ".html";
}

void write_trial_files(const std::filesystem::path& dir, const TrialView& trial,
                       const TrialContext* context) {
  const TrialPictures pictures = trial_pictures(trial, context);
  const std::pair<const char*, std::string> files[] = {
      {"graph.dot", pictures.graph_dot},
      {"graph.svg", pictures.graph_svg},
      {"gantt.svg", pictures.gantt_svg},
      {"trial.html", trial_page(trial, context, pictures)},
  };
  for (const auto& [name, text] : files) replace_file_or_throw(dir / name, text, SyncToDisk::no);
}

std::string run_report_html(const RunReportInput& input) {
  // Order by key (then by line).
  std::vector<std::pair<OutcomeKey, std::size_t>> order;
  std::vector<TrialView> parsed;
  std::vector<TrialOutcome> outcomes;
  for (std::size_t i = 0; i < input.trials.size(); ++i) {
    order.emplace_back(input.trials[i].key, i);
    if (const auto& view = input.trials[i].view) {
      parsed.push_back(*view);
      outcomes.push_back(view->outcome);
    }
  }
  std::sort(order.begin(), order.end());

  std::string out = page_head("lipbench report: " + input.title);
  out += "<header><h1>lipbench report</h1>\n<p class=\"run\"><code>" + esc(input.title) +
         "</code></p>\n";
  if (!input.description.empty()) out += "<p class=\"run\">" + esc(input.description) + "</p>\n";
  out += "<nav><a href=\"#tables\">Tables</a><a href=\"#charts\">Charts</a>";
  for (const auto& section : input.extra_sections) {
    out += "<a href=\"#" + esc(section.id) + "\">" + esc(section.heading) + "</a>";
  }
  out += "<a href=\"#failures\">Failures</a><a href=\"#trials\">Trials</a></nav>\n</header>\n";

  std::vector<Table> built;
  if (!input.tables)
    built = build_tables(outcomes, input.specs.empty() ? paper_table_specs() : input.specs);
  const std::vector<Table>& tables = input.tables ? *input.tables : built;
  RenderOptions render;
  render.paper = input.paper;
  out += "<section id=\"tables\">\n<h2>Tables</h2>\n";
  if (!input.paper) {
    out +=
        "<p class=\"note\">The paper's values are not shown (results/paper/tables.json "
        "could not be read).</p>\n";
  }
  out += render_html(tables, render);
  if (!input.fidelity.empty()) {
    out +=
        "<h3 id=\"fidelity\">Fidelity to the paper</h3>\n<p class=\"note\">Per table: the "
        "root-mean-square difference from the paper's success rates and SPLs, and the row groups "
        "(a row in one environment) whose best method by success rate is the paper's "
        "(docs/fidelity.md).</p>\n" +
        render_fidelity_html(input.fidelity) + "\n";
  }
  out += "</section>\n";

  out += "<section id=\"charts\">\n<h2>Success rate and SPL per method</h2>\n";
  if (tables.empty()) out += "<p>No trial of the run's experiments has a table.</p>\n";
  for (const Table& t : tables) {
    out += "<figure class=\"chart\" data-table=\"" + esc(t.spec.id) + "\">\n<figcaption>Table " +
           esc(t.spec.id) + ": " + esc(t.spec.title) +
           ". Bars: our value; whiskers: 95 % Wilson interval (success rate) and 95 % "
           "percentile-bootstrap interval (SPL)" +
           (input.paper ? "; black tick: the paper's value" : "") + ".</figcaption>\n" +
           table_bar_chart(t, input.paper) + "</figure>\n";
  }
  out += "</section>\n";
  out += sections_html(input.extra_sections);

  out += failures_section(parsed);

  out += fmt::format("<section id=\"trials\">\n<h2>Trials ({})</h2>\n", input.trials.size());
  out +=
      "<p class=\"note\">One row per trial record, ordered by trial and method; each links to "
      "the record's page with its instruction, LLM call summary, dependency graph and Gantt "
      "chart.</p>\n<table class=\"trials\">\n<thead><tr><th>Trial</th><th>Method</th>"
      "<th>Result</th><th>Steps (min)</th><th>SPL</th><th>LLM calls</th></tr></thead>\n<tbody>\n";
  for (const auto& [key, i] : order) {
    const Result<TrialView>& view = input.trials[i].view;
    if (!view) {
      out += "<tr class=\"trial invalid\"><td colspan=\"6\" class=\"fail\">record " +
             std::to_string(i + 1) + " cannot be shown: " + esc(view.error().message) +
             "</td></tr>\n";
      continue;
    }
    const TrialView& t = *view;
    const auto& o = t.outcome;
    const std::string status = o.success ? "ok" : "fail";
    const std::string name =
        o.key.trial + (o.key.repeat ? fmt::format(" #{}", o.key.repeat) : std::string());
    out += "<tr class=\"trial\" data-trial=\"" + esc(o.key.trial) + "\" data-planner=\"" +
           esc(o.key.planner) + "\"><td><a href=\"" + esc(trial_page_path(o.key)) + "\">" +
           esc(name) + "</a></td><td>" + esc(o.method_name()) + "</td><td class=\"" + status +
           "\">" +
           esc(o.success ? "✓ success"
                         : "✗ " + (o.failure_kind.empty() ? std::string("?") : o.failure_kind)) +
           "</td><td class=\"num\">" + fmt::format("{} ({})", o.steps, o.min_steps) +
           "</td><td class=\"num\">" + fmt::format("{:.2f}", t.spl) + "</td><td class=\"num\">" +
           std::to_string(o.llm_calls) + "</td></tr>\n";
  }
  out += "</tbody>\n</table>\n</section>\n";
  return out + page_foot("lipbench report: " + input.title);
}

std::string sections_page_html(const std::string& title, const std::string& description,
                               const std::vector<PageSection>& sections) {
  std::string out = page_head("lipbench report: " + title);
  out += "<header><h1>lipbench report</h1>\n<p class=\"run\"><code>" + esc(title) + "</code></p>\n";
  if (!description.empty()) out += "<p class=\"run\">" + esc(description) + "</p>\n";
  out += "<nav>";
  for (const auto& section : sections) {
    out += "<a href=\"#" + esc(section.id) + "\">" + esc(section.heading) + "</a>";
  }
  out += "</nav>\n</header>\n" + sections_html(sections);
  return out + page_foot("lipbench report: " + title);
}

void write_run_report(const std::filesystem::path& dir, const RunReportInput& input) {
  replace_file_or_throw(dir / "report.html", run_report_html(input));
}

void reset_trial_pages(const std::filesystem::path& dir) {
  const auto pages = dir / "trials";
  std::error_code ec;
  std::filesystem::remove_all(pages, ec);
  if (ec) throw std::runtime_error(pages.string() + ": cannot be removed: " + ec.message());
  std::filesystem::create_directories(pages, ec);
  if (ec) throw std::runtime_error(pages.string() + ": cannot be created: " + ec.message());
}

void write_trial_record_page(const std::filesystem::path& dir, const nlohmann::json& record,
                             const std::map<std::string, TrialContext>& contexts) {
  const auto view = parse_trial_view(record);
  if (!view) return;
  const auto c = contexts.find(view->outcome.key.trial);
  const TrialContext* context = c == contexts.end() ? nullptr : &c->second;
  replace_file_or_throw(
      dir / trial_page_path(view->outcome.key),
      trial_page(*view, context, trial_pictures(*view, context), "../report.html"), SyncToDisk::no);
}

void write_trial_pages(const std::filesystem::path& dir, const std::vector<nlohmann::json>& records,
                       const std::map<std::string, TrialContext>& contexts, unsigned threads) {
  // The pages are independent.
  for_each_index_in_parallel(records.size(), threads, [&](std::size_t i) {
    write_trial_record_page(dir, records[i], contexts);
  });
}

}  // namespace lipbench::report
