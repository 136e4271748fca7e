// The paper-layout tables as Markdown, CSV, LaTeX and JSON.

#include <fmt/format.h>

#include <sstream>

#include "metrics/table_cells.h"
#include "metrics/tables.h"
#include "util/strings.h"

namespace lipbench {

using namespace table_cells;

namespace {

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

std::string render_markdown(const std::vector<Table>& tables, const RenderOptions& options) {
  std::ostringstream out;
  out << "# Tables II–V\n\n";
  if (!options.preamble.empty()) out << options.preamble << "\n\n";
  if (tables.empty()) out << "No trial of an experiment with tables in this run.\n";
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
        out << "| " << (first ? row : "") << " | " << markdown_escape(t.method_names(method))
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
      out << "| " << c.row << " | " << markdown_escape(t.method_names(c.method)) << " | " << c.env
          << " | " << s.trials << " | "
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
          << csv_field(t.method_names(c.method)) << "," << csv_field(c.env) << "," << s.trials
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
        out << (first ? latex_escape(row) : "") << " & " << latex_escape(t.method_names(method));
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
          {"method_name", t.method_names(c.method)},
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
