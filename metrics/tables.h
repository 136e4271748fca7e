#pragma once
// Tables II–V of the paper from trial outcomes: the table layouts (rows: instruction groups,
// constraints or levels; one row per method; per environment the success rate, SPL and process
// time), the paper's published values (results/paper/tables.json) for a side-by-side comparison,
// and renderers to Markdown, CSV, LaTeX and JSON. Pure functions: no harness, no files except
// PaperTables::load.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "metrics/aggregate.h"
#include "metrics/outcome.h"
#include "util/result.h"

namespace lipbench {

/// What a table's rows are.
enum class TableDimension { group, constraint, level };

/// "group", "constraint" or "level".
std::string_view to_string(TableDimension dimension);

/// The layout of one table.
struct TableSpec {
  std::string id;          ///< "II"
  std::string title;       ///< "Experiment 1: results for each instruction group"
  std::string experiment;  ///< trials of this experiment only: "exp1"
  TableDimension dimension = TableDimension::group;
  std::vector<std::string> rows;  ///< the paper's row keys in order ("G1".."G4")
  std::vector<std::string> envs;  ///< the paper's environments in order ("A", "B")
};

/// The layouts of Tables II, III, IV and V.
std::vector<TableSpec> paper_table_specs();

/// What the tables need to know of one experiment (its experiment file).
struct ExperimentLayout {
  std::string id;                        ///< "exp1", or a user experiment's id
  std::string description;               ///< the experiment file's description; may be empty
  std::vector<std::string> groups;       ///< its suites' ids in order ("G1".."G4")
  std::vector<std::string> envs;         ///< its environments in order
  std::vector<std::string> constraints;  ///< its constraints in order
  std::vector<std::string> levels;       ///< its levels in order; empty when it has none
};

/// The table layouts of the given experiments, in their order: for "exp1" and "exp2" the
/// paper's Tables II-V (ids "II".."V", compared with the paper's values); for any other
/// experiment E, with the same columns and intervals, table "E-group" (rows: its suites), "E-
/// constraint" (rows: its constraints) and, when E has levels, "E-level" (rows: its levels).
std::vector<TableSpec> experiment_table_specs(const std::vector<ExperimentLayout>& experiments);

/// Planners in table order: lip-llm, roco, smart-llm (those present), then the others by name.
std::vector<std::string> order_methods(const std::set<std::string>& planners);

/// One cell of a table: a method on one row key in one environment.
struct TableCell {
  std::string row;
  std::string method;  ///< registry name
  std::string env;
  CellStats stats;
};

/// A table filled from outcomes. Only rows, methods and environments with trials appear: the
/// spec's rows and environments in its order, then any others found, by name.
struct Table {
  TableSpec spec;
  std::vector<std::string> rows;
  std::vector<std::string> methods;
  std::vector<std::string> envs;
  std::vector<TableCell> cells;  ///< row-major: row, method, env; cells without trials left out
  MethodNames method_names;      ///< how `methods` are shown: their records' planner_name

  /// The statistics of a cell, nullptr when it has no trials.
  const CellStats* find(const std::string& row, const std::string& method,
                        const std::string& env) const;
};

/// Fills the tables of `specs` from `outcomes` (in any order: each cell's outcomes are sorted by
/// key before aggregation, so the result does not depend on the order trials finished in).
/// Tables without any trial are left out. The cells are aggregated on `threads` threads at once
/// (at least 1); the result does not depend on their number.
std::vector<Table> build_tables(std::span<const TrialOutcome> outcomes,
                                const std::vector<TableSpec>& specs,
                                const AggregateOptions& options = {}, unsigned threads = 1);

/// One published cell: success rate, SPL and process time (nullopt where the paper has "-").
struct PaperCell {
  std::optional<double> success_rate;
  std::optional<double> spl;
  std::optional<double> time_s;
};

/// The paper's published values of Tables II–V (results/paper/tables.json).
class PaperTables {
 public:
  /// Parses the document; errors name `source` and the JSON path at fault.
  static Result<PaperTables> parse(const nlohmann::json& document, const std::string& source);
  /// Reads and parses a file.
  static Result<PaperTables> load(const std::filesystem::path& path);

  /// The published cell, nullptr when the paper has no such cell.
  const PaperCell* find(const std::string& table, const std::string& row, const std::string& method,
                        const std::string& env) const;
  /// Number of cells.
  std::size_t size() const { return cells_.size(); }
  /// Where the values were transcribed from.
  const std::string& citation() const { return citation_; }

 private:
  std::map<std::tuple<std::string, std::string, std::string, std::string>, PaperCell> cells_;
  std::string citation_;
};

/// What the renderers show.
struct RenderOptions {
  const PaperTables* paper = nullptr;  ///< when set: the published value and the difference
  bool details = true;                 ///< Markdown: a table of every statistic under each table
  std::string preamble;                ///< Markdown: text after the title (for example the run)
};

/// Markdown: per table its paper layout (best value per row group and column in bold, as the
/// paper underlines it), a note on process time, and the details table.
std::string render_markdown(const std::vector<Table>& tables, const RenderOptions& options = {});
/// CSV, one line per cell with every statistic (and with a paper, its values and differences).
std::string render_csv(const std::vector<Table>& tables, const RenderOptions& options = {});
/// LaTeX (booktabs): one table environment per table in the paper's layout, best values
/// underlined.
std::string render_latex(const std::vector<Table>& tables, const RenderOptions& options = {});
/// JSON: every table with its layout and every cell's statistics (and paper values).
nlohmann::json tables_to_json(const std::vector<Table>& tables, const RenderOptions& options = {});

/// A rate as the paper prints it: two decimals ("0.93").
std::string format_rate(double value);
/// A time as the paper prints it: three significant digits ("21.0", "117", "8.42").
std::string format_time(double seconds);

}  // namespace lipbench
