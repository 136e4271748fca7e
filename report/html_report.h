#pragma once
// The HTML pages (docs/report.md): `report.html` of a run directory with one page per trial
// record under `trials/`, and `trial.html` of `lipbench plan --out`. Each page is self-contained:
// inline CSS and SVG, no script, no request to the network, so that it opens from disk in any
// browser. They are polyglot: well-formed XML as well as HTML5.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "metrics/fidelity.h"
#include "metrics/tables.h"
#include "report/trial_view.h"

namespace lipbench::report {

/// The pictures of one trial.
struct TrialPictures {
  std::string graph_dot;  ///< the dependency graph in Graphviz DOT
  std::string graph_svg;  ///< the dependency graph as SVG
  std::string gantt_svg;  ///< the Gantt chart as SVG
};

/// Draws the graph and the Gantt chart of a trial; `context` may be null (no catalog entry).
TrialPictures trial_pictures(const TrialView& trial, const TrialContext* context);

/// The page section of a trial (<section class="trial">, or a collapsed <details class="trial">
/// when `collapsed`): instruction, result, LLM call summary (calls, tokens, cache hits, LLM
/// time), dependency graph and Gantt chart.
std::string trial_section(const TrialView& trial, const TrialContext* context,
                          const TrialPictures& pictures, bool collapsed);

/// The whole page of one trial (trial.html, or a page under a run's trials/); `back_href`, when
/// not empty, is linked as the way back to the run's report.
std::string trial_page(const TrialView& trial, const TrialContext* context,
                       const TrialPictures& pictures, const std::string& back_href = "");

/// Writes DIR/graph.dot, DIR/graph.svg, DIR/gantt.svg and DIR/trial.html of a trial (DIR must
/// exist); throws std::runtime_error naming a file that cannot be written.
void write_trial_files(const std::filesystem::path& dir, const TrialView& trial,
                       const TrialContext* context);

/// A section of a page: its id (the anchor of the page's navigation), its heading and its body
/// (HTML, escaped by its maker).
struct PageSection {
  std::string id;
  std::string heading;
  std::string body;
};

/// What report.html shows.
struct RunReportInput {
  std::string title;                   ///< the page title, e.g. the run directory
  std::string description;             ///< a paragraph on the run (model, revision, status)
  std::vector<TrialSummary> trials;    ///< the summaries of the lines of trials.jsonl, in order
  const PaperTables* paper = nullptr;  ///< the paper's values, when available
  std::vector<TableSpec> specs;  ///< the tables to show; empty: Tables II-V (paper_table_specs)
  /// The fidelity to the paper (metrics/fidelity.h) of this run and of the noiseless model's run
  /// beside it; empty: no fidelity section.
  std::vector<FidelityColumn> fidelity;
  /// Sections after the charts (the ablation and same-model tables of `reproduce`).
  std::vector<PageSection> extra_sections;
  /// The tables (build_tables of the trials' outcomes, in order, with `specs`) when the caller
  /// has built them already; std::nullopt: built here.
  std::optional<std::vector<Table>> tables;
};

/// The page of a trial record relative to the run directory: "trials/<trial>--<planner>.html"
/// ("...--<planner>--<repeat>.html" for repeats after the first), with every character other than
/// a letter, digit, '-' or '.' of the trial id written as '_' (":" is not portable in file names).
std::string trial_page_path(const OutcomeKey& key);

/// report.html: the run, Tables II–V beside the paper's values, a bar chart per table, the
/// failures by planner (kinds and the most frequent reasons), and one row per trial record,
/// ordered by trial, planner and repeat, linking to the record's page (trial_page_path). A record
/// that cannot be parsed gets a row naming the problem. The page ends with <footer
/// id="report-end">. The detail (graph, Gantt chart, LLM calls) is on the trial pages, so that the
/// report of a run of thousands of trials stays small and opens fast.
std::string run_report_html(const RunReportInput& input);

/// A self-contained page in the report's style (inline CSS, no script, well-formed XML): a
/// heading `title`, the paragraph `description` (escaped here), a navigation to the sections and
/// the sections in order, ending with <footer id="report-end">. The page of a sweep.
std::string sections_page_html(const std::string& title, const std::string& description,
                               const std::vector<PageSection>& sections);

/// Writes DIR/report.html (run_report_html). Throws std::runtime_error naming the file when it
/// cannot be written.
void write_run_report(const std::filesystem::path& dir, const RunReportInput& input);

/// Removes DIR/trials with the pages of an earlier run and makes it again, empty. Throws
/// std::runtime_error naming the folder when it cannot be removed or made.
void reset_trial_pages(const std::filesystem::path& dir);

/// Writes the page of one trial record (trial_page, linking back to ../report.html) to
/// DIR/trial_page_path(key); a record that cannot be parsed gets no page. The instruction and
/// robots come from `contexts` (by trial id). Thread-safe for distinct records. Throws
/// std::runtime_error naming a file that cannot be written.
void write_trial_record_page(const std::filesystem::path& dir, const nlohmann::json& record,
                             const std::map<std::string, TrialContext>& contexts);

/// write_trial_record_page of every record, on `threads` threads at once (at least 1); the first
/// error is thrown once every thread is done.
void write_trial_pages(const std::filesystem::path& dir, const std::vector<nlohmann::json>& records,
                       const std::map<std::string, TrialContext>& contexts, unsigned threads);

}  // namespace lipbench::report
