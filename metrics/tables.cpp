#include "metrics/tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "util/xml.h"

namespace lipbench {

namespace {

/// The three metrics of the paper's layout.
enum class Metric { success_rate, spl, time };
constexpr Metric kMetrics[] = {Metric::success_rate, Metric::spl, Metric::time};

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

/// The value of a metric as printed, for comparisons that agree with what the reader sees.
std::optional<double> displayed(const CellStats* s, Metric m) {
  if (!s) return std::nullopt;
  auto v = metric_value(*s, m);
  if (!v) return std::nullopt;
  return std::stod(format_metric(m, *v));
}

/// Methods holding the best printed value of a metric in a row group of one environment
/// (highest rate, lowest time; ties all count). Empty when fewer than two methods have values.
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

/// One metric of one cell as the paper layout prints it.
struct CellText {
  std::string ours = "n/a";          ///< our value; "n/a" without trials, "-" without a value
  bool best = false;                 ///< the best of its row group
  std::optional<std::string> paper;  ///< the paper's value ("-" where it has none) when shown
  std::string diff;                  ///< ours minus the paper's; empty when either is missing
};

CellText cell_text(const Table& t, const RenderOptions& o, const std::string& row,
                   const std::string& method, const std::string& env, Metric m) {
  CellText c;
  const CellStats* s = t.find(row, method, env);
  const auto v = s ? metric_value(*s, m) : std::nullopt;
  if (s) {
    c.ours = v ? format_metric(m, *v) : "-";
    c.best = best_methods(t, row, env, m).count(method) > 0;
  }
  if (const PaperCell* p = paper_cell(o, t, row, method, env)) {
    const auto pv = paper_value(*p, m);
    c.paper = pv ? format_metric(m, *pv) : std::string("-");
    if (pv && v) c.diff = format_diff(m, *v - *pv);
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

std::string join(const std::set<std::string>& items, const char* sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_number(std::optional<double> v) { return v ? fmt::format("{:.6g}", *v) : ""; }

std::string latex_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
      case '%':
      case '$':
      case '#':
      case '_':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string markdown_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|' || c == '*' || c == '_') out += '\\';
    out += c;
  }
  return out;
}

nlohmann::json interval_json(const Interval& i) {
  return nlohmann::json::array({i.lower, i.upper});
}

template <typename T>
nlohmann::json optional_json(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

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

std::string method_display_name(const std::string& planner) {
  if (planner == "lip-llm") return "LiP-LLM";
  if (planner == "roco") return "RoCo";
  if (planner == "smart-llm") return "SMART-LLM";
  return planner;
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
                                const AggregateOptions& options) {
  std::vector<Table> tables;
  for (const TableSpec& spec : specs) {
    using CellKey = std::tuple<std::string, std::string, std::string>;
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
    for (const auto& row : t.rows) {
      for (const auto& method : t.methods) {
        for (const auto& env : t.envs) {
          auto it = groups.find({row, method, env});
          if (it == groups.end()) continue;
          std::vector<const TrialOutcome*>& group = it->second;
          std::sort(group.begin(), group.end(),
                    [](const TrialOutcome* a, const TrialOutcome* b) { return a->key < b->key; });
          t.cells.push_back({row, method, env, aggregate(group, options)});
        }
      }
    }
    tables.push_back(std::move(t));
  }
  return tables;
}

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

std::string format_rate(double value) { return fmt::format("{:.2f}", value); }

std::string format_time(double seconds) {
  // Decide on the digits after rounding, so that 99.96 prints as "100", not "100.0".
  if (std::round(seconds * 10) / 10 >= 100) return fmt::format("{:.0f}", seconds);
  if (std::round(seconds * 100) / 100 >= 10) return fmt::format("{:.1f}", seconds);
  return fmt::format("{:.2f}", seconds);
}

std::string render_markdown(const std::vector<Table>& tables, const RenderOptions& options) {
  std::ostringstream out;
  out << "# Tables II–V\n\n";
  if (!options.preamble.empty()) out << options.preamble << "\n\n";
  if (tables.empty()) out << "No trial of Experiment 1 or 2 in this run.\n";
  const std::string sources = join(time_sources(tables), ", ");
  for (const Table& t : tables) {
    out << "## Table " << t.spec.id << ": " << t.spec.title << "\n\n";
    out << "| " << row_heading(t.spec.dimension) << " | Method |";
    for (const auto& env : t.envs) {
      out << " " << env << ": Success Rate ↑ | " << env << ": SPL ↑ | " << env << ": Time [s] ↓ |";
    }
    out << "\n|---|---|";
    for (std::size_t i = 0; i < t.envs.size(); ++i) out << "---:|---:|---:|";
    out << "\n";
    for (const auto& row : t.rows) {
      bool first = true;
      for (const auto& method : t.methods) {
        out << "| " << (first ? row : "") << " | " << markdown_escape(method_display_name(method))
            << " |";
        first = false;
        for (const auto& env : t.envs) {
          for (Metric m : kMetrics) {
            const CellText c = cell_text(t, options, row, method, env, m);
            std::string cell = c.best ? "**" + c.ours + "**" : c.ours;
            if (c.paper) cell += " (" + *c.paper + (c.diff.empty() ? "" : "; " + c.diff) + ")";
            out << " " << cell << " |";
          }
        }
        out << "\n";
      }
    }
    out << "\nSuccess Rate: successful trials / trials. SPL: equation (4). Time: mean process "
           "time of the successful trials (\"-\" when none succeeded)"
        << (sources.empty() ? "" : "; LLM time " + sources) << ". Bold: best of the row group.";
    if (options.paper) out << " In parentheses: the paper's value; our value minus the paper's.";
    out << "\n\n";
    if (!options.details) continue;
    out << "| " << row_heading(t.spec.dimension)
        << " | Method | Env | Trials | Success Rate [95 % Wilson] | SPL [95 % bootstrap] | "
           "Time [s] [95 % bootstrap] | LLM time [s] | Makespan [s] | LLM calls | "
           "Tokens in / out | Cache hits | Failures |\n"
        << "|---|---|---|---:|---|---|---|---:|---:|---:|---:|---:|---|\n";
    for (const auto& c : t.cells) {
      const CellStats& s = c.stats;
      out << "| " << c.row << " | " << markdown_escape(method_display_name(c.method)) << " | "
          << c.env << " | " << s.trials << " | "
          << fmt::format("{} [{}, {}]", format_rate(s.success_rate),
                         format_rate(s.success_rate_ci.lower), format_rate(s.success_rate_ci.upper))
          << " | "
          << fmt::format("{} [{}, {}]", format_rate(s.spl), format_rate(s.spl_ci.lower),
                         format_rate(s.spl_ci.upper))
          << " | ";
      if (s.process_time_s) {
        out << fmt::format("{} [{}, {}] ({} ok)", format_time(*s.process_time_s),
                           format_time(s.process_time_ci->lower),
                           format_time(s.process_time_ci->upper), s.successes);
      } else {
        out << "-";
      }
      out << " | " << (s.llm_time_s ? format_time(*s.llm_time_s) : "-") << " | "
          << (s.makespan_s ? format_time(*s.makespan_s) : "-") << " | "
          << fmt::format("{:.1f}", s.llm_calls) << " | "
          << fmt::format("{:.0f} / {:.0f}", s.tokens_in, s.tokens_out) << " | "
          << (s.cache_hit_rate ? fmt::format("{:.0f} %", *s.cache_hit_rate * 100) : "-") << " | "
          << (s.failures.empty() ? "none" : failures_text(s, ", ", " ")) << " |\n";
    }
    out << "\n";
  }
  return out.str();
}

std::string render_html(const std::vector<Table>& tables, const RenderOptions& options) {
  std::ostringstream out;
  if (tables.empty()) out << "<p>No trial of Experiment 1 or 2 in this run.</p>\n";
  const std::string sources = join(time_sources(tables), ", ");
  for (const Table& t : tables) {
    out << "<section class=\"paper-table\" data-table=\"" << xml_escape(t.spec.id) << "\">\n"
        << "<h3>Table " << xml_escape(t.spec.id) << ": " << xml_escape(t.spec.title) << "</h3>\n"
        << "<table class=\"results\">\n<thead>\n<tr><th rowspan=\"2\">"
        << row_heading(t.spec.dimension) << "</th><th rowspan=\"2\">Method</th>";
    for (const auto& env : t.envs) {
      out << "<th colspan=\"3\">Environment " << xml_escape(env) << "</th>";
    }
    out << "</tr>\n<tr>";
    for (std::size_t i = 0; i < t.envs.size(); ++i) {
      out << "<th>Success Rate ↑</th><th>SPL ↑</th><th>Time [s] ↓</th>";
    }
    out << "</tr>\n</thead>\n<tbody>\n";
    for (const auto& row : t.rows) {
      bool first = true;
      for (const auto& method : t.methods) {
        out << "<tr>";
        if (first) {
          out << "<th rowspan=\"" << t.methods.size() << "\">" << xml_escape(row) << "</th>";
        }
        first = false;
        out << "<td class=\"method\">" << xml_escape(method_display_name(method)) << "</td>";
        for (const auto& env : t.envs) {
          const CellStats* s = t.find(row, method, env);
          for (Metric m : kMetrics) {
            const CellText c = cell_text(t, options, row, method, env, m);
            std::string tip = s ? fmt::format("{} trials, {} succeeded", s->trials, s->successes)
                                : std::string("no trials");
            if (s && m == Metric::success_rate) {
              tip += fmt::format("; 95 % Wilson [{}, {}]", format_rate(s->success_rate_ci.lower),
                                 format_rate(s->success_rate_ci.upper));
            } else if (s && m == Metric::spl) {
              tip += fmt::format("; 95 % bootstrap [{}, {}]", format_rate(s->spl_ci.lower),
                                 format_rate(s->spl_ci.upper));
            }
            out << "<td class=\"" << (c.best ? "num best" : "num") << "\" title=\""
                << xml_escape(tip) << "\"><span class=\"ours\">" << xml_escape(c.ours) << "</span>";
            if (c.paper) {
              out << " <span class=\"paper\">" << xml_escape(*c.paper) << "</span>";
              if (!c.diff.empty())
                out << " <span class=\"diff\">" << xml_escape(c.diff) << "</span>";
            }
            out << "</td>";
          }
        }
        out << "</tr>\n";
      }
    }
    out << "</tbody>\n</table>\n<p class=\"table-note\">Success Rate: successful trials / "
           "trials. SPL: equation (4). Time: mean process time of the successful trials (\"-\" "
           "when none succeeded)"
        << xml_escape(sources.empty() ? "" : "; LLM time " + sources)
        << ". Bold: best of the row group.";
    if (options.paper) {
      out << " Grey: the paper's value; then our value minus the paper's.";
    }
    out << "</p>\n</section>\n";
  }
  return out.str();
}

std::string render_csv(const std::vector<Table>& tables, const RenderOptions& options) {
  std::ostringstream out;
  out << "table,row,method,method_name,env,trials,successes,success_rate,success_rate_low,"
         "success_rate_high,spl,spl_low,spl_high,time_s,time_low,time_high,llm_time_s,"
         "makespan_s,llm_calls,tokens_in,tokens_out,cache_hit_rate,failures";
  if (options.paper) {
    out << ",paper_success_rate,paper_spl,paper_time_s,diff_success_rate,diff_spl,diff_time_s";
  }
  out << "\n";
  for (const Table& t : tables) {
    for (const auto& c : t.cells) {
      const CellStats& s = c.stats;
      out << t.spec.id << "," << csv_field(c.row) << "," << csv_field(c.method) << ","
          << csv_field(method_display_name(c.method)) << "," << csv_field(c.env) << "," << s.trials
          << "," << s.successes << "," << csv_number(s.success_rate) << ","
          << csv_number(s.success_rate_ci.lower) << "," << csv_number(s.success_rate_ci.upper)
          << "," << csv_number(s.spl) << "," << csv_number(s.spl_ci.lower) << ","
          << csv_number(s.spl_ci.upper) << "," << csv_number(s.process_time_s) << ","
          << csv_number(s.process_time_ci ? std::optional(s.process_time_ci->lower) : std::nullopt)
          << ","
          << csv_number(s.process_time_ci ? std::optional(s.process_time_ci->upper) : std::nullopt)
          << "," << csv_number(s.llm_time_s) << "," << csv_number(s.makespan_s) << ","
          << csv_number(s.llm_calls) << "," << csv_number(s.tokens_in) << ","
          << csv_number(s.tokens_out) << "," << csv_number(s.cache_hit_rate) << ","
          << csv_field(failures_text(s, ";", ":"));
      if (options.paper) {
        const PaperCell* p = paper_cell(options, t, c.row, c.method, c.env);
        for (Metric m : kMetrics) out << "," << csv_number(p ? paper_value(*p, m) : std::nullopt);
        for (Metric m : kMetrics) {
          auto pv = p ? paper_value(*p, m) : std::nullopt;
          auto v = metric_value(s, m);
          out << "," << csv_number(pv && v ? std::optional(*v - *pv) : std::nullopt);
        }
      }
      out << "\n";
    }
  }
  return out.str();
}

std::string render_latex(const std::vector<Table>& tables, const RenderOptions& options) {
  std::ostringstream out;
  out << "% Tables II-V written by lipbench; needs \\usepackage{booktabs}.\n";
  if (options.paper) out << "% In parentheses: the paper's value and our value minus it.\n";
  for (const Table& t : tables) {
    out << "\n\\begin{table}[t]\n\\centering\n\\caption{" << latex_escape(t.spec.title)
        << "}\n\\label{tab:" << t.spec.id << "}\n\\begin{tabular}{ll";
    for (std::size_t i = 0; i < t.envs.size(); ++i) out << "rrr";
    out << "}\n\\toprule\n &";
    for (const auto& env : t.envs) {
      out << " & \\multicolumn{3}{c}{Environment " << latex_escape(env) << "}";
    }
    out << " \\\\\n";
    for (std::size_t i = 0; i < t.envs.size(); ++i) {
      out << "\\cmidrule(lr){" << 3 + 3 * i << "-" << 5 + 3 * i << "}";
    }
    out << "\n & Method";
    for (std::size_t i = 0; i < t.envs.size(); ++i) {
      out << " & Success Rate $\\uparrow$ & SPL $\\uparrow$ & Time [s] $\\downarrow$";
    }
    out << " \\\\\n";
    for (const auto& row : t.rows) {
      out << "\\midrule\n";
      bool first = true;
      for (const auto& method : t.methods) {
        out << (first ? latex_escape(row) : "") << " & "
            << latex_escape(method_display_name(method));
        first = false;
        for (const auto& env : t.envs) {
          const CellStats* s = t.find(row, method, env);
          const PaperCell* p = paper_cell(options, t, row, method, env);
          for (Metric m : kMetrics) {
            std::string cell = "n/a";
            std::optional<double> v;
            if (s) {
              v = metric_value(*s, m);
              cell = v ? format_metric(m, *v) : "-";
              if (best_methods(t, row, env, m).count(method)) cell = "\\underline{" + cell + "}";
            }
            if (p) {
              auto pv = paper_value(*p, m);
              cell += "\\,{\\scriptsize(" + (pv ? format_metric(m, *pv) : std::string("-"));
              if (pv && v) cell += ", $" + format_diff(m, *v - *pv) + "$";
              cell += ")}";
            }
            out << " & " << cell;
          }
        }
        out << " \\\\\n";
      }
    }
    out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  }
  return out.str();
}

nlohmann::json tables_to_json(const std::vector<Table>& tables, const RenderOptions& options) {
  nlohmann::json out = nlohmann::json::array();
  for (const Table& t : tables) {
    nlohmann::json cells = nlohmann::json::array();
    for (const auto& c : t.cells) {
      const CellStats& s = c.stats;
      nlohmann::json j = {
          {"row", c.row},
          {"method", c.method},
          {"method_name", method_display_name(c.method)},
          {"env", c.env},
          {"trials", s.trials},
          {"successes", s.successes},
          {"success_rate", s.success_rate},
          {"success_rate_ci", interval_json(s.success_rate_ci)},
          {"spl", s.spl},
          {"spl_ci", interval_json(s.spl_ci)},
          {"time_s", optional_json(s.process_time_s)},
          {"time_ci", s.process_time_ci ? interval_json(*s.process_time_ci) : nullptr},
          {"llm_time_s", optional_json(s.llm_time_s)},
          {"makespan_s", optional_json(s.makespan_s)},
          {"llm_calls", s.llm_calls},
          {"tokens_in", s.tokens_in},
          {"tokens_out", s.tokens_out},
          {"total_llm_calls", s.total_llm_calls},
          {"total_cache_hits", s.total_cache_hits},
          {"cache_hit_rate", optional_json(s.cache_hit_rate)},
          {"failures", s.failures},
          {"time_sources", s.time_sources},
      };
      if (const PaperCell* p = paper_cell(options, t, c.row, c.method, c.env)) {
        nlohmann::json paper, diff;
        for (Metric m : kMetrics) {
          auto pv = paper_value(*p, m);
          auto v = metric_value(s, m);
          paper[metric_key(m)] = optional_json(pv);
          diff[metric_key(m)] = pv && v ? nlohmann::json(*v - *pv) : nlohmann::json(nullptr);
        }
        j["paper"] = paper;
        j["diff"] = diff;
      }
      cells.push_back(std::move(j));
    }
    out.push_back({{"id", t.spec.id},
                   {"title", t.spec.title},
                   {"experiment", t.spec.experiment},
                   {"dimension", std::string(to_string(t.spec.dimension))},
                   {"rows", t.rows},
                   {"methods", t.methods},
                   {"envs", t.envs},
                   {"cells", cells}});
  }
  nlohmann::json doc = {{"tables", out}};
  if (options.paper) doc["paper_citation"] = options.paper->citation();
  return doc;
}

}  // namespace lipbench
