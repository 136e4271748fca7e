#pragma once
// The files of a run directory (docs/running-experiments.md): manifest.json, trials.jsonl, the
// tables (tables.md, tables.csv, tables.tex, tables.json) and report.html, shared by `run`,
// `reproduce`, `merge` and `report`.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "metrics/outcome.h"
#include "metrics/tables.h"

namespace lipbench::app {

/// The version of the manifest layout.
inline constexpr int kManifestFormat = 1;

/// DIR/manifest.json.
std::filesystem::path manifest_path(const std::filesystem::path& dir);
/// DIR/trials.jsonl.
std::filesystem::path trials_path(const std::filesystem::path& dir);

/// Reads DIR/manifest.json; throws std::runtime_error naming the file when it is missing or not
/// a manifest (an object with a "run" object).
nlohmann::json read_manifest(const std::filesystem::path& dir);

/// Writes DIR/manifest.json through a temporary file and a rename, so that a reader never sees a
/// half-written manifest. Throws std::runtime_error naming the file on failure.
void write_manifest(const std::filesystem::path& dir, const nlohmann::json& manifest);

/// The JSON paths at which two manifests' "run" objects differ (the settings a resumed or merged
/// run must share), each with both values; empty when they agree.
std::vector<std::string> run_differences(const nlohmann::json& a, const nlohmann::json& b);

/// The git revision of the source tree the program was built from ("<hash>" or "<hash>-dirty"),
/// "unknown" when it cannot be found.
std::string git_revision();

/// The versions of lipbench and of what it was built with.
nlohmann::json build_versions();

/// The command line of this process, read from /proc/self/cmdline (empty when unavailable).
std::vector<std::string> process_command_line();

/// The published values shipped with the source tree: <source>/results/paper/tables.json.
std::filesystem::path default_paper_file();

/// How write_tables renders.
struct TablesOutput {
  bool paper = false;      ///< show the paper's values and the differences
  std::string paper_file;  ///< empty: default_paper_file()
};

/// Renders Tables II–V of `outcomes` into DIR/tables.{md,csv,tex,json}, with a preamble that
/// describes the run of `manifest` (may be null). Returns the Markdown. Throws
/// std::runtime_error for an unreadable paper file or a file that cannot be written.
std::string write_tables(const std::filesystem::path& dir,
                         const std::vector<TrialOutcome>& outcomes, const nlohmann::json& manifest,
                         const TablesOutput& output);

/// The paper's published values: output.paper_file, else default_paper_file(). Throws
/// std::runtime_error naming the file when it cannot be read or parsed.
PaperTables load_paper_tables(const TablesOutput& output);

/// Writes OUT/report.html (docs/report.md) from the records of RUN/trials.jsonl: the tables
/// beside the paper's values (left out with a note when the paper file cannot be read), the
/// charts, the failures by planner and a section per trial. Instructions and robots come from
/// `catalog`; when it is null, from the scenarios directory named in the manifest (else the
/// default one), and a catalog that cannot be loaded only costs the instructions (a warning on
/// stderr). Throws std::runtime_error naming a file that cannot be read or written.
void write_report(const std::filesystem::path& out, const std::filesystem::path& run,
                  const nlohmann::json& manifest, const TablesOutput& output,
                  const ScenarioCatalog* catalog);

/// Reads and parses DIR/trials.jsonl for reporting; a torn last line is left out with a warning
/// on stderr. Throws std::runtime_error naming the file and line of a corrupt record.
std::vector<TrialOutcome> load_outcomes(const std::filesystem::path& dir);

}  // namespace lipbench::app
