#pragma once
// The rendered files of a run directory (docs/running-experiments.md): the tables (tables.md,
// tables.csv, tables.tex, tables.json) and report.html, shared by `run`, `reproduce`, `merge`
// and `report`. Errored trials (infrastructure errors, not outcomes) are left out of both, and
// the tables say how many and why.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/run_directory.h"
#include "experiments/run_plan.h"
#include "metrics/fidelity.h"
#include "metrics/outcome.h"
#include "metrics/tables.h"
#include "report/trial_view.h"
#include "scenarios/scenario.h"

namespace lipbench::experiments {

/// The paper's published values: output.paper_file, else default_paper_file(). Throws
/// std::runtime_error naming the file when it cannot be read or parsed.
PaperTables load_paper_tables(const TablesOutput& output);

/// The errored outcomes of a run, left out of its tables.
struct LeftOut {
  std::size_t count = 0;
  std::map<std::string, std::size_t> by_error;  ///< per LLM error kind ("http", "timeout", ...)
};

/// The fidelity to the paper of a run's tables (the document of tables_to_json) and, when the
/// run has a baseline (output.baseline or the manifest's "fidelity_baseline"), of the baseline's
/// tables.json beside it. A baseline that cannot be read costs its column (a warning on stderr).
std::vector<FidelityColumn> fidelity_columns(const nlohmann::json& tables,
                                             const nlohmann::json& manifest,
                                             const TablesOutput& output, const PaperTables& paper);

/// The outcomes of `trials` that the tables show (returned, in order) and the errored ones
/// (`left_out`); a summary without an outcome is in neither.
std::vector<TrialOutcome> tabulated(const std::vector<report::TrialSummary>& trials,
                                    LeftOut& left_out);

/// The scenario catalog a run was made from (the manifest's scenarios_dir, else the default
/// directory); nullopt, with a warning on stderr that says what is done `without` it, when it
/// cannot be loaded.
std::optional<ScenarioCatalog> load_run_catalog(const nlohmann::json& manifest,
                                                const std::string& without);

/// The tables of every experiment of the catalog (Tables II-V for exp1 and exp2, group,
/// constraint and level tables for the others); Tables II-V alone without a catalog.
std::vector<TableSpec> catalog_table_specs(const ScenarioCatalog* catalog);

/// Renders Tables II–V of the records of DIR/trials.jsonl (their summaries `trials`, in file
/// order) into OUT/tables.{md,csv,tex,json}, with a preamble that describes the run of `manifest`
/// (may be null) and the trials left out. Returns the Markdown. Throws std::runtime_error for an
/// unreadable paper file or a file that cannot be written. `built`, when given, receives the
/// tables (for write_report of the same records, which then need not build them again).
std::string write_tables(const std::filesystem::path& out,
                         const std::vector<report::TrialSummary>& trials,
                         const nlohmann::json& manifest, const TablesOutput& output,
                         std::vector<Table>* built = nullptr);

/// Writes OUT/report.html (docs/report.md) and, after emptying OUT/trials, a page per record
/// there, from the records of RUN/trials.jsonl: the tables beside the paper's values (left out
/// with a note when the paper file cannot be read), the charts, the ablation and same-model tables
/// of RUN/studies.json (when there), the failures by planner and a row per trial linking to its
/// page. Instructions and robots come from `catalog`; when it is null, from the scenarios
/// directory named in the manifest (else the default one), and a catalog that cannot be loaded
/// only costs the instructions (a warning on stderr). Throws std::runtime_error naming a file
/// that cannot be read or written.
void write_report(const std::filesystem::path& out, const std::filesystem::path& run,
                  const nlohmann::json& manifest, const TablesOutput& output,
                  const ScenarioCatalog* catalog);
/// Writes OUT/report.html alone (the trial pages are written already) from the summaries of the
/// records of RUN/trials.jsonl (`trials`, in file order); `tables`, when given, are the tables
/// write_tables built from the same summaries and `output`.
void write_report(const std::filesystem::path& out, const std::filesystem::path& run,
                  const nlohmann::json& manifest, const TablesOutput& output,
                  std::vector<report::TrialSummary> trials,
                  const std::vector<Table>* tables = nullptr);

}  // namespace lipbench::experiments
