#pragma once
// The cells of the paper-layout tables as every renderer prints them: the three metrics, their
// formatting, the best value of a row group, and the paper's value beside ours. Shared by the
// renderers in metrics/table_render.cpp and report/tables_html.cpp.

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "metrics/tables.h"

namespace lipbench::table_cells {

/// The three metrics of the paper's layout.
enum class Metric { success_rate, spl, time };
inline constexpr Metric kMetrics[] = {Metric::success_rate, Metric::spl, Metric::time};

/// The metric's key in the JSON form: "success_rate", "spl", "time_s".
const char* metric_key(Metric m);

/// Our value of the metric in a cell; std::nullopt when it has none (no successful trial).
std::optional<double> metric_value(const CellStats& s, Metric m);

/// The paper's value of the metric; std::nullopt where the paper has none.
std::optional<double> paper_value(const PaperCell& p, Metric m);

/// A value as printed: rates with two decimals, times [s] with one.
std::string format_metric(Metric m, double v);

/// A signed difference as printed ("+0.05", "-1.2"), never "-0.00".
std::string format_diff(Metric m, double d);

/// The heading of the row column: "Group", "Constraint" or "Level".
std::string row_heading(TableDimension d);

/// The value of a metric as printed, for comparisons that agree with what the reader sees.
std::optional<double> displayed(const CellStats* s, Metric m);

/// Methods holding the best printed value of a metric in a row group of one environment
/// (highest rate, lowest time; ties all count). Empty when fewer than two methods have values.
std::set<std::string> best_methods(const Table& t, const std::string& row, const std::string& env,
                                   Metric m);

/// The paper's cell for our cell when the options carry the paper's values; else nullptr.
const PaperCell* paper_cell(const RenderOptions& o, const Table& t, const std::string& row,
                            const std::string& method, const std::string& env);

/// One metric of one cell as the paper layout prints it.
struct CellText {
  std::string ours = "n/a";          ///< our value; "n/a" without trials, "-" without a value
  bool best = false;                 ///< the best of its row group
  std::optional<std::string> paper;  ///< the paper's value ("-" where it has none) when shown
  std::string diff;                  ///< ours minus the paper's; empty when either is missing
};

/// The text of one metric of one cell.
CellText cell_text(const Table& t, const RenderOptions& o, const std::string& row,
                   const std::string& method, const std::string& env, Metric m);

/// The cell's failure counts as "kind<kv>count" joined by `sep`.
std::string failures_text(const CellStats& s, const char* sep, const char* kv);

/// The LLM time sources of every cell of the tables, without "none".
std::set<std::string> time_sources(const std::vector<Table>& tables);

}  // namespace lipbench::table_cells
