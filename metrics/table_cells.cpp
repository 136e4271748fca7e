#include "metrics/table_cells.h"

#include <fmt/format.h>

#include <cmath>

namespace lipbench::table_cells {

const char* metric_key(Metric m) {
  switch (m) {
    case Metric::success_rate:
      return "success_rate";
    case Metric::spl:
      return "spl";
    case Metric::time:
      return "time_s";
  }
  return "";
}

std::optional<double> metric_value(const CellStats& s, Metric m) {
  switch (m) {
    case Metric::success_rate:
      return s.success_rate;
    case Metric::spl:
      return s.spl;
    case Metric::time:
      return s.process_time_s;
  }
  return std::nullopt;
}

std::optional<double> paper_value(const PaperCell& p, Metric m) {
  switch (m) {
    case Metric::success_rate:
      return p.success_rate;
    case Metric::spl:
      return p.spl;
    case Metric::time:
      return p.time_s;
  }
  return std::nullopt;
}

std::string format_metric(Metric m, double v) {
  return m == Metric::time ? format_time(v) : format_rate(v);
}

std::string format_diff(Metric m, double d) {
  // Rounded first so that a difference never prints as "-0.00".
  const double scale = m == Metric::time ? 10 : 100;
  const double r = std::round(d * scale) / scale;
  return m == Metric::time ? fmt::format("{:+.1f}", r == 0 ? 0.0 : r)
                           : fmt::format("{:+.2f}", r == 0 ? 0.0 : r);
}

std::string row_heading(TableDimension d) {
  switch (d) {
    case TableDimension::group:
      return "Group";
    case TableDimension::constraint:
      return "Constraint";
    case TableDimension::level:
      return "Level";
  }
  return "";
}

std::optional<double> displayed(const CellStats* s, Metric m) {
  if (!s) return std::nullopt;
  auto v = metric_value(*s, m);
  if (!v) return std::nullopt;
  return std::stod(format_metric(m, *v));
}

std::set<std::string> best_methods(const Table& t, const std::string& row, const std::string& env,
                                   Metric m) {
  std::optional<double> best;
  int with_value = 0;
  for (const auto& method : t.methods) {
    auto v = displayed(t.find(row, method, env), m);
    if (!v) continue;
    ++with_value;
    if (!best || (m == Metric::time ? *v < *best : *v > *best)) best = v;
  }
  std::set<std::string> out;
  if (with_value < 2) return out;
  for (const auto& method : t.methods) {
    auto v = displayed(t.find(row, method, env), m);
    if (v && *v == *best) out.insert(method);
  }
  return out;
}

const PaperCell* paper_cell(const RenderOptions& o, const Table& t, const std::string& row,
                            const std::string& method, const std::string& env) {
  return o.paper ? o.paper->find(t.spec.id, row, method, env) : nullptr;
}

CellText cell_text(const Table& t, const RenderOptions& o, const std::string& row,
                   const std::string& method, const std::string& env, Metric m) {
  CellText c;
  const CellStats* s = t.find(row, method, env);
  // Our value as a flag and a number, not an optional: GCC 12 warns of a read of an unset
  // optional in the difference below (-Wmaybe-uninitialized) although it is tested.
  bool have_ours = false;
  double ours = 0;
  if (s) {
    if (const auto v = metric_value(*s, m)) {
      have_ours = true;
      ours = *v;
    }
    c.ours = have_ours ? format_metric(m, ours) : "-";
    c.best = best_methods(t, row, env, m).count(method) > 0;
  }
  if (const PaperCell* p = paper_cell(o, t, row, method, env)) {
    const auto pv = paper_value(*p, m);
    c.paper = pv ? format_metric(m, *pv) : std::string("-");
    if (pv && have_ours) c.diff = format_diff(m, ours - *pv);
  }
  return c;
}

std::string failures_text(const CellStats& s, const char* sep, const char* kv) {
  std::string out;
  for (const auto& [kind, count] : s.failures) {
    out += (out.empty() ? "" : sep) + kind + kv + std::to_string(count);
  }
  return out;
}

std::set<std::string> time_sources(const std::vector<Table>& tables) {
  std::set<std::string> out;
  for (const auto& t : tables)
    for (const auto& c : t.cells)
      out.insert(c.stats.time_sources.begin(), c.stats.time_sources.end());
  out.erase("none");
  return out;
}

}  // namespace lipbench::table_cells
