#pragma once
// How close a run's tables are to the paper's: per table, the root-mean-square error of success
// rate and of SPL over the cells the paper publishes, and the number of row groups (a row in one
// environment) whose best method is the paper's best. docs/fidelity.md discusses the figures.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/tables.h"

namespace lipbench {

/// The fidelity of one table.
struct TableFidelity {
  std::string table;        ///< "II", "III", ...
  int cells = 0;            ///< cells with both a value of ours and the paper's
  double success_rmse = 0;  ///< over those cells
  double spl_rmse = 0;      ///< over those cells
  int row_groups = 0;       ///< (row, environment) pairs with every paper method of ours
  int best_matches = 0;     ///< of those, the ones whose best method is the paper's
  bool operator==(const TableFidelity&) const = default;
};

/// The fidelity of every table of `tables` (the document of tables_to_json) that the paper has,
/// for the methods `methods` (empty: every method of the paper). The best method of a row group
/// is the one with the highest success rate (then SPL); where the paper's best ties, any of the
/// tied methods matches.
std::vector<TableFidelity> table_fidelity(const nlohmann::json& tables, const PaperTables& paper);

/// The fidelity as JSON: [{"table", "cells", "success_rmse", "spl_rmse", "row_groups",
/// "best_matches"}, ...].
nlohmann::json fidelity_to_json(const std::vector<TableFidelity>& fidelity);

/// A labelled fidelity for rendering ("this run (paper's pairing)", "noiseless reference model").
struct FidelityColumn {
  std::string label;
  std::vector<TableFidelity> tables;
};

/// Markdown: one row per table, the columns' RMSEs and best-method matches side by side, and a
/// total of the best-method matches.
std::string render_fidelity_markdown(const std::vector<FidelityColumn>& columns);

/// The same as an HTML table (escaped), for report.html.
std::string render_fidelity_html(const std::vector<FidelityColumn>& columns);

}  // namespace lipbench
