// The paper's values of Tables II-V (results/paper/), read for comparison.

#include <fstream>
#include <sstream>

#include "metrics/table_cells.h"
#include "metrics/tables.h"

namespace lipbench {

using namespace table_cells;

Result<PaperTables> PaperTables::parse(const nlohmann::json& document, const std::string& source) {
  PaperTables paper;
  auto bad = [&](const std::string& path, const std::string& what) {
    return fail(source + ": " + path + ": " + what);
  };
  if (!document.is_object()) return bad("$", "expected an object");
  if (auto c = document.find("citation"); c != document.end() && c->is_string()) {
    paper.citation_ = c->get<std::string>();
  }
  const auto tables = document.find("tables");
  if (tables == document.end() || !tables->is_object()) {
    return bad("tables", "expected an object of tables by id");
  }
  for (const auto& [id, table] : tables->items()) {
    const std::string tpath = "tables." + id;
    const auto rows = table.find("rows");
    if (!table.is_object() || rows == table.end() || !rows->is_object()) {
      return bad(tpath + ".rows", "expected an object of rows");
    }
    for (const auto& [row, methods] : rows->items()) {
      if (!methods.is_object()) return bad(tpath + ".rows." + row, "expected an object of methods");
      for (const auto& [method, envs] : methods.items()) {
        const std::string mpath = tpath + ".rows." + row + "." + method;
        if (!envs.is_object()) return bad(mpath, "expected an object of environments");
        for (const auto& [env, values] : envs.items()) {
          const std::string epath = mpath + "." + env;
          if (!values.is_object()) return bad(epath, "expected an object of metrics");
          PaperCell cell;
          for (Metric m : kMetrics) {
            const auto v = values.find(metric_key(m));
            if (v == values.end()) return bad(epath, std::string("missing ") + metric_key(m));
            if (v->is_null()) continue;
            if (!v->is_number()) {
              return bad(epath + "." + metric_key(m), "expected a number or null");
            }
            const double x = v->get<double>();
            (m == Metric::success_rate ? cell.success_rate
             : m == Metric::spl        ? cell.spl
                                       : cell.time_s) = x;
          }
          paper.cells_[{id, row, method, env}] = cell;
        }
      }
    }
  }
  return paper;
}

Result<PaperTables> PaperTables::load(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return fail(path.string() + ": cannot be read");
  nlohmann::json document = nlohmann::json::parse(in, nullptr, false);
  if (document.is_discarded()) return fail(path.string() + ": not valid JSON");
  return parse(document, path.string());
}

const PaperCell* PaperTables::find(const std::string& table, const std::string& row,
                                   const std::string& method, const std::string& env) const {
  auto it = cells_.find({table, row, method, env});
  return it == cells_.end() ? nullptr : &it->second;
}

}  // namespace lipbench
