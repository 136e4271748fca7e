#include "metrics/tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "util/parallel.h"
#include "util/xml.h"

namespace lipbench {

std::string_view to_string(TableDimension dimension) {
  switch (dimension) {
    case TableDimension::group:
      return "group";
    case TableDimension::constraint:
      return "constraint";
    case TableDimension::level:
      return "level";
  }
  return "";
}

std::vector<TableSpec> paper_table_specs() {
  return {
      {"II",
       "Experiment 1: results for each instruction group",
       "exp1",
       TableDimension::group,
       {"G1", "G2", "G3", "G4"},
       {"A", "B"}},
      {"III",
       "Experiment 1: result for each constraint",
       "exp1",
       TableDimension::constraint,
       {"C1", "C2", "C3"},
       {"A", "B"}},
      {"IV",
       "Experiment 2: results for each instruction level",
       "exp2",
       TableDimension::level,
       {"L1", "L2", "L3"},
       {"C"}},
      {"V",
       "Experiment 2: result for each constraint",
       "exp2",
       TableDimension::constraint,
       {"C1", "C2", "C3"},
       {"C"}},
  };
}

std::vector<TableSpec> experiment_table_specs(const std::vector<ExperimentLayout>& experiments) {
  const std::vector<TableSpec> paper = paper_table_specs();
  std::vector<TableSpec> out;
  for (const ExperimentLayout& e : experiments) {
    if (e.id == "exp1" || e.id == "exp2") {
      for (const TableSpec& spec : paper) {
        if (spec.experiment == e.id) out.push_back(spec);
      }
      continue;
    }
    const std::string name = e.description.empty() ? "Experiment " + e.id : e.description;
    out.push_back({e.id + "-group", name + ": results for each instruction group", e.id,
                   TableDimension::group, e.groups, e.envs});
    out.push_back({e.id + "-constraint", name + ": result for each constraint", e.id,
                   TableDimension::constraint, e.constraints, e.envs});
    if (!e.levels.empty()) {
      out.push_back({e.id + "-level", name + ": results for each instruction level", e.id,
                     TableDimension::level, e.levels, e.envs});
    }
  }
  return out;
}

std::vector<std::string> order_methods(const std::set<std::string>& planners) {
  std::vector<std::string> out;
  for (const char* known : {"lip-llm", "roco", "smart-llm"}) {
    if (planners.count(known)) out.push_back(known);
  }
  for (const auto& p : planners) {
    if (p != "lip-llm" && p != "roco" && p != "smart-llm") out.push_back(p);
  }
  return out;
}

const CellStats* Table::find(const std::string& row, const std::string& method,
                             const std::string& env) const {
  for (const auto& c : cells) {
    if (c.row == row && c.method == method && c.env == env) return &c.stats;
  }
  return nullptr;
}

std::vector<Table> build_tables(std::span<const TrialOutcome> outcomes,
                                const std::vector<TableSpec>& specs,
                                const AggregateOptions& options, unsigned threads) {
  std::vector<Table> tables;
  const MethodNames names(outcomes);
  using CellKey = std::tuple<std::string, std::string, std::string>;
  // Each table's cells with their outcomes, aggregated once every table is laid out.
  std::vector<std::map<CellKey, std::vector<const TrialOutcome*>>> table_groups;
  std::vector<std::pair<TableCell*, std::vector<const TrialOutcome*>*>> cells;
  for (const TableSpec& spec : specs) {
    std::map<CellKey, std::vector<const TrialOutcome*>> groups;
    std::set<std::string> rows, methods, envs;
    for (const TrialOutcome& o : outcomes) {
      if (o.parts.experiment != spec.experiment) continue;
      const std::string& row = spec.dimension == TableDimension::group        ? o.parts.group
                               : spec.dimension == TableDimension::constraint ? o.parts.constraint
                                                                              : o.parts.level;
      if (row.empty()) continue;
      groups[{row, o.key.planner, o.parts.env}].push_back(&o);
      rows.insert(row);
      methods.insert(o.key.planner);
      envs.insert(o.parts.env);
    }
    if (groups.empty()) continue;
    auto in_spec_order = [](const std::vector<std::string>& order, std::set<std::string> present) {
      std::vector<std::string> out;
      for (const auto& k : order) {
        if (present.erase(k)) out.push_back(k);
      }
      out.insert(out.end(), present.begin(), present.end());
      return out;
    };
    Table t;
    t.spec = spec;
    t.rows = in_spec_order(spec.rows, rows);
    t.envs = in_spec_order(spec.envs, envs);
    t.methods = order_methods(methods);
    t.method_names = names;
    for (const auto& row : t.rows) {
      for (const auto& method : t.methods) {
        for (const auto& env : t.envs) {
          if (groups.count({row, method, env})) t.cells.push_back({row, method, env, {}});
        }
      }
    }
    tables.push_back(std::move(t));
    table_groups.push_back(std::move(groups));
  }
  for (std::size_t i = 0; i < tables.size(); ++i) {
    for (TableCell& cell : tables[i].cells) {
      cells.emplace_back(&cell, &table_groups[i].at({cell.row, cell.method, cell.env}));
    }
  }
  // The cells are independent (each bootstrap has its own seeded generator).
  for_each_index_in_parallel(cells.size(), threads, [&](std::size_t i) {
    std::vector<const TrialOutcome*>& group = *cells[i].second;
    std::sort(group.begin(), group.end(),
              [](const TrialOutcome* a, const TrialOutcome* b) { return a->key < b->key; });
    cells[i].first->stats = aggregate(group, options);
  });
  return tables;
}

std::string format_rate(double value) { return fmt::format("{:.2f}", value); }

std::string format_time(double seconds) {
  // Decide on the digits after rounding, so that 99.96 prints as "100", not "100.0".
  if (std::round(seconds * 10) / 10 >= 100) return fmt::format("{:.0f}", seconds);
  if (std::round(seconds * 100) / 100 >= 10) return fmt::format("{:.1f}", seconds);
  return fmt::format("{:.2f}", seconds);
}

}  // namespace lipbench
