#include "report/tables_html.h"

#include <fmt/format.h>

#include <sstream>

#include "metrics/table_cells.h"
#include "util/strings.h"
#include "util/xml.h"

namespace lipbench {

using namespace table_cells;

std::string render_html(const std::vector<Table>& tables, const RenderOptions& options) {
  std::ostringstream out;
  if (tables.empty()) out << "<p>No trial of an experiment with tables in this run.</p>\n";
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
        out << "<td class=\"method\">" << xml_escape(t.method_names(method)) << "</td>";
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

}  // namespace lipbench
