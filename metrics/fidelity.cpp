#include "metrics/fidelity.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "util/xml.h"

namespace lipbench {

namespace {

/// The methods the paper compares.
const std::vector<std::string>& paper_methods() {
  static const std::vector<std::string> methods{"lip-llm", "roco", "smart-llm"};
  return methods;
}

struct Values {
  double success = 0;
  double spl = 0;
};

/// The indices of the best methods (highest success rate, then SPL), ties included.
std::vector<std::size_t> best_of(const std::vector<Values>& values) {
  std::vector<std::size_t> best;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (best.empty()) {
      best.push_back(i);
      continue;
    }
    const Values& b = values[best.front()];
    const auto key = std::tie(values[i].success, values[i].spl);
    if (key > std::tie(b.success, b.spl)) {
      best = {i};
    } else if (key == std::tie(b.success, b.spl)) {
      best.push_back(i);
    }
  }
  return best;
}

}  // namespace

std::vector<TableFidelity> table_fidelity(const nlohmann::json& tables, const PaperTables& paper) {
  std::vector<TableFidelity> result;
  for (const auto& table : tables.value("tables", nlohmann::json::array())) {
    const std::string id = table.value("id", std::string());
    std::map<std::tuple<std::string, std::string, std::string>, Values> ours;  // row, env, method
    for (const auto& cell : table.value("cells", nlohmann::json::array())) {
      if (!cell.contains("success_rate") || !cell["success_rate"].is_number()) continue;
      ours[{cell.value("row", std::string()), cell.value("env", std::string()),
            cell.value("method", std::string())}] = {cell["success_rate"].get<double>(),
                                                     cell.value("spl", 0.0)};
    }
    TableFidelity f;
    f.table = id;
    double success_sq = 0, spl_sq = 0;
    for (const auto& row : table.value("rows", std::vector<std::string>())) {
      for (const auto& env : table.value("envs", std::vector<std::string>())) {
        std::vector<Values> mine, theirs;
        bool complete = true;
        for (const auto& method : paper_methods()) {
          const PaperCell* published = paper.find(id, row, method, env);
          if (!published || !published->success_rate || !published->spl) continue;
          auto it = ours.find({row, env, method});
          if (it == ours.end()) {
            complete = false;
            continue;
          }
          ++f.cells;
          success_sq += std::pow(it->second.success - *published->success_rate, 2);
          spl_sq += std::pow(it->second.spl - *published->spl, 2);
          mine.push_back(it->second);
          theirs.push_back({*published->success_rate, *published->spl});
        }
        if (!complete || mine.size() < 2) continue;
        ++f.row_groups;
        const auto our_best = best_of(mine);
        // The paper prints two decimals: its ties are ties of the printed values.
        std::vector<std::size_t> paper_best;
        double top = -1;
        for (const auto& v : theirs) top = std::max(top, v.success);
        for (std::size_t i = 0; i < theirs.size(); ++i) {
          if (theirs[i].success == top) paper_best.push_back(i);
        }
        if (paper_best.size() > 1) {
          std::vector<Values> tied;
          for (auto i : paper_best) tied.push_back(theirs[i]);
          std::vector<std::size_t> by_spl;
          for (auto i : best_of(tied)) by_spl.push_back(paper_best[i]);
          paper_best = by_spl;
        }
        bool match = false;
        for (auto i : our_best) {
          for (auto j : paper_best) match = match || i == j;
        }
        // A tie of ours matches only a tie of the paper's.
        if (match && (our_best.size() == 1 || paper_best.size() > 1)) ++f.best_matches;
      }
    }
    if (f.cells == 0) continue;
    f.success_rmse = std::sqrt(success_sq / f.cells);
    f.spl_rmse = std::sqrt(spl_sq / f.cells);
    result.push_back(f);
  }
  return result;
}

nlohmann::json fidelity_to_json(const std::vector<TableFidelity>& fidelity) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& f : fidelity) {
    list.push_back({{"table", f.table},
                    {"cells", f.cells},
                    {"success_rmse", f.success_rmse},
                    {"spl_rmse", f.spl_rmse},
                    {"row_groups", f.row_groups},
                    {"best_matches", f.best_matches}});
  }
  return list;
}

namespace {

/// The tables of any column, in the order of their first appearance.
std::vector<std::string> table_ids(const std::vector<FidelityColumn>& columns) {
  std::vector<std::string> ids;
  for (const auto& c : columns) {
    for (const auto& t : c.tables) {
      if (std::find(ids.begin(), ids.end(), t.table) == ids.end()) ids.push_back(t.table);
    }
  }
  return ids;
}

const TableFidelity* find_table(const FidelityColumn& column, const std::string& id) {
  for (const auto& t : column.tables) {
    if (t.table == id) return &t;
  }
  return nullptr;
}

/// The cells of one row: per column success RMSE, SPL RMSE, best matches.
std::vector<std::string> row_cells(const std::vector<FidelityColumn>& columns,
                                   const std::string& id) {
  std::vector<std::string> cells;
  for (const auto& c : columns) {
    const TableFidelity* t = find_table(c, id);
    if (!t) {
      cells.insert(cells.end(), {"-", "-", "-"});
      continue;
    }
    cells.push_back(fmt::format("{:.3f}", t->success_rmse));
    cells.push_back(fmt::format("{:.3f}", t->spl_rmse));
    cells.push_back(fmt::format("{} of {}", t->best_matches, t->row_groups));
  }
  return cells;
}

std::vector<std::string> total_cells(const std::vector<FidelityColumn>& columns) {
  std::vector<std::string> cells;
  for (const auto& c : columns) {
    int matches = 0, groups = 0;
    for (const auto& t : c.tables) {
      matches += t.best_matches;
      groups += t.row_groups;
    }
    cells.insert(cells.end(), {"", "", fmt::format("{} of {}", matches, groups)});
  }
  return cells;
}

}  // namespace

std::string render_fidelity_markdown(const std::vector<FidelityColumn>& columns) {
  std::string text = "| table |";
  std::string rule = "|---|";
  for (const auto& c : columns) {
    text += fmt::format(" {0}: success RMSE | {0}: SPL RMSE | {0}: best method as in the paper |",
                        c.label);
    rule += "---:|---:|---:|";
  }
  text += "\n" + rule + "\n";
  auto line = [&](const std::string& first, const std::vector<std::string>& cells) {
    text += "| " + first + " |";
    for (const auto& c : cells) text += " " + c + " |";
    text += "\n";
  };
  for (const auto& id : table_ids(columns)) line(id, row_cells(columns, id));
  line("all", total_cells(columns));
  return text;
}

std::string render_fidelity_html(const std::vector<FidelityColumn>& columns) {
  std::string html = "<table class=\"fidelity\"><thead><tr><th rowspan=\"2\">table</th>";
  for (const auto& c : columns) html += "<th colspan=\"3\">" + xml_escape(c.label) + "</th>";
  html += "</tr><tr>";
  for (std::size_t i = 0; i < columns.size(); ++i) {
    html += "<th>success RMSE</th><th>SPL RMSE</th><th>best method as in the paper</th>";
  }
  html += "</tr></thead><tbody>";
  auto line = [&](const std::string& first, const std::vector<std::string>& cells) {
    html += "<tr><td>" + xml_escape(first) + "</td>";
    for (const auto& c : cells) html += "<td>" + xml_escape(c) + "</td>";
    html += "</tr>";
  };
  for (const auto& id : table_ids(columns)) line(id, row_cells(columns, id));
  line("all", total_cells(columns));
  return html + "</tbody></table>";
}

}  // namespace lipbench
