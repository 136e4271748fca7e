#pragma once
// Charts of a run (docs/report.md): per table of the paper a bar chart of success rate and SPL
// per method and row (group, constraint or level) in each environment, with whiskers for the
// 95 % intervals (Wilson for the success rate, percentile bootstrap for SPL, as metrics/ computes
// them) and the paper's value as a black tick; and the failures of each planner by kind.

#include <map>
#include <string>

#include "metrics/tables.h"

namespace lipbench::report {

/// The fill colour of a method's bars ("#1f77b4" for lip-llm, ...; others from a palette by
/// their position in `methods`).
std::string method_colour(const std::string& method, const std::vector<std::string>& methods);

/// The bar chart of one table as an SVG document (class "bar-chart"): two panels, success rate
/// above SPL, one cluster per environment and row, one <g class="metric-bar"> per method with a
/// <g class="interval"> whisker and, where `paper` has the cell, a <g class="paper-value"> tick.
std::string table_bar_chart(const Table& table, const PaperTables* paper);

/// Failed trials of each planner by failure kind (planner -> kind -> count).
using FailureCounts = std::map<std::string, std::map<std::string, std::size_t>>;

/// A horizontal stacked bar per planner (class "failure-chart"): its failed trials split by
/// failure kind, with a legend. `trials` gives each planner's number of trials (the bar's scale);
/// planners are shown by `names`.
std::string failure_chart(const FailureCounts& failures,
                          const std::map<std::string, std::size_t>& trials,
                          const MethodNames& names);

}  // namespace lipbench::report
