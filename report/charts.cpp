#include "report/charts.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "report/svg.h"

namespace lipbench::report {

namespace {

constexpr const char* kPalette[] = {"#9467bd", "#8c564b", "#e377c2",
                                    "#7f7f7f", "#bcbd22", "#17becf"};
constexpr const char* kKindPalette[] = {"#d62728", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                                        "#7f7f7f", "#bcbd22", "#17becf", "#1f77b4", "#2ca02c"};

// Bar chart layout [px].
constexpr double kLeft = 56;
constexpr double kRight = 16;
constexpr double kPanel = 150;
constexpr double kPanelGap = 56;
constexpr double kTop = 50;
constexpr double kBarWidth = 16;
constexpr double kClusterGap = 18;

}  // namespace

std::string method_colour(const std::string& method, const std::vector<std::string>& methods) {
  if (method == "lip-llm") return "#1f77b4";
  if (method == "roco") return "#ff7f0e";
  if (method == "smart-llm") return "#2ca02c";
  std::size_t others = 0;
  for (const auto& m : methods) {
    if (m == method) break;
    if (m != "lip-llm" && m != "roco" && m != "smart-llm") ++others;
  }
  return kPalette[others % std::size(kPalette)];
}

std::string table_bar_chart(const Table& table, const PaperTables* paper) {
  struct Cluster {
    std::string env, row;
  };
  std::vector<Cluster> clusters;
  for (const auto& env : table.envs) {
    for (const auto& row : table.rows) clusters.push_back({env, row});
  }
  const double methods = static_cast<double>(std::max<std::size_t>(table.methods.size(), 1));
  const double cluster_width = methods * kBarWidth + kClusterGap;
  const double plot_width = std::max(static_cast<double>(clusters.size()) * cluster_width, 200.0);
  struct PanelSpec {
    const char* name;
    const char* interval;
  };
  const PanelSpec panels[] = {{"Success rate", "95 % Wilson"}, {"SPL", "95 % bootstrap"}};
  auto panel_title = [&](const PanelSpec& panel) {
    return std::string(panel.name) + " (whiskers: " + panel.interval + ")";
  };
  // The legend (the methods, then the paper's tick) starts at kLeft; x of each entry.
  std::vector<double> legend_x;
  double legend_end = kLeft;
  for (const auto& method : table.methods) {
    legend_x.push_back(legend_end);
    legend_end += 16 + monospace_width(char_count(table.method_names(method)), 12) + 14;
  }
  const double paper_x = legend_end;
  if (paper) legend_end += 18 + monospace_width(char_count("paper"), 12);
  // Wide enough for the plot, the legend and the panel titles (bold: a little wider per glyph).
  double width = std::max(kLeft + plot_width, legend_end) + kRight;
  for (const auto& panel : panels) {
    width =
        std::max(width, kLeft + 1.1 * monospace_width(char_count(panel_title(panel)), 12) + kRight);
  }
  const double height = kTop + 2 * kPanel + kPanelGap + 44;
  Svg svg(width, height, "bar-chart",
          "Table " + table.spec.id + ": success rate and SPL per method with 95 % intervals");

  for (std::size_t m = 0; m < table.methods.size(); ++m) {
    const std::string& method = table.methods[m];
    svg.rect(legend_x[m], 8, 12, 12, attribute("fill", method_colour(method, table.methods)));
    svg.text(legend_x[m] + 16, 18, table.method_names(method),
             " font-size=\"12\" fill=\"#222222\"");
  }
  if (paper) {
    svg.line(paper_x, 14, paper_x + 14, 14, " stroke=\"#000000\" stroke-width=\"2.5\"");
    svg.text(paper_x + 18, 18, "paper", " font-size=\"12\" fill=\"#222222\"");
  }

  for (int p = 0; p < 2; ++p) {
    const double top = kTop + p * (kPanel + kPanelGap);
    const double bottom = top + kPanel;
    auto y_of = [&](double v) { return bottom - std::clamp(v, 0.0, 1.0) * kPanel; };
    svg.begin_group("panel", {}, attribute("data-metric", p == 0 ? "success_rate" : "spl"));
    svg.text(kLeft, top - 8, panel_title(panels[p]),
             " font-size=\"12\" font-weight=\"bold\" fill=\"#222222\"");
    for (double v : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      svg.line(kLeft, y_of(v), kLeft + plot_width, y_of(v),
               v == 0 ? " stroke=\"#444444\"" : " stroke=\"#e0e0e0\"");
      svg.text(kLeft - 6, y_of(v) + 4, fmt::format("{:.2f}", v),
               " font-size=\"10\" fill=\"#444444\"", Anchor::end);
    }
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      const double x0 = kLeft + kClusterGap / 2 + static_cast<double>(c) * cluster_width;
      svg.text(x0 + methods * kBarWidth / 2, bottom + 14, clusters[c].env + " " + clusters[c].row,
               " font-size=\"10\" fill=\"#333333\"", Anchor::middle);
      for (std::size_t m = 0; m < table.methods.size(); ++m) {
        const std::string& method = table.methods[m];
        const CellStats* s = table.find(clusters[c].row, method, clusters[c].env);
        if (!s) continue;
        const double value = p == 0 ? s->success_rate : s->spl;
        const Interval ci = p == 0 ? s->success_rate_ci : s->spl_ci;
        const double x = x0 + static_cast<double>(m) * kBarWidth;
        svg.begin_group("metric-bar",
                        fmt::format("{} {} {}: {} {:.2f} [{:.2f}, {:.2f}] ({} trials)",
                                    table.method_names(method), clusters[c].env, clusters[c].row,
                                    panels[p].name, value, ci.lower, ci.upper, s->trials),
                        attribute("data-method", method) + attribute("data-env", clusters[c].env) +
                            attribute("data-row", clusters[c].row));
        svg.rect(x + 1, y_of(value), kBarWidth - 2, bottom - y_of(value),
                 attribute("fill", method_colour(method, table.methods)));
        svg.begin_group("interval");
        const double mid = x + kBarWidth / 2;
        svg.line(mid, y_of(ci.lower), mid, y_of(ci.upper),
                 " stroke=\"#222222\" stroke-width=\"1\"");
        svg.line(mid - 3, y_of(ci.lower), mid + 3, y_of(ci.lower), " stroke=\"#222222\"");
        svg.line(mid - 3, y_of(ci.upper), mid + 3, y_of(ci.upper), " stroke=\"#222222\"");
        svg.end_group();
        const PaperCell* published =
            paper ? paper->find(table.spec.id, clusters[c].row, method, clusters[c].env) : nullptr;
        const std::optional<double> pv =
            published ? (p == 0 ? published->success_rate : published->spl) : std::nullopt;
        if (pv) {
          svg.begin_group("paper-value", fmt::format("paper: {:.2f}", *pv));
          svg.line(x, y_of(*pv), x + kBarWidth, y_of(*pv),
                   " stroke=\"#000000\" stroke-width=\"2.5\"");
          svg.end_group();
        }
        svg.end_group();
      }
    }
    svg.end_group();
  }
  return svg.str();
}

std::string failure_chart(const FailureCounts& failures,
                          const std::map<std::string, std::size_t>& trials,
                          const MethodNames& names) {
  std::set<std::string> kinds;
  std::set<std::string> planners;
  for (const auto& [planner, by_kind] : failures) {
    planners.insert(planner);
    for (const auto& [kind, n] : by_kind) kinds.insert(kind);
  }
  for (const auto& [planner, n] : trials) planners.insert(planner);
  const std::vector<std::string> order = order_methods(planners);
  const std::vector<std::string> kind_list(kinds.begin(), kinds.end());
  auto kind_colour = [&](const std::string& kind) {
    const auto i = std::find(kind_list.begin(), kind_list.end(), kind) - kind_list.begin();
    return std::string(kKindPalette[static_cast<std::size_t>(i) % std::size(kKindPalette)]);
  };
  constexpr double left = 110, plot = 560, row = 26, top = 34;
  const double height =
      top + static_cast<double>(std::max<std::size_t>(order.size(), 1)) * row + 30;
  Svg svg(left + plot + 90, height, "failure-chart", "Failed trials per planner by failure kind");
  double lx = left;
  for (const auto& kind : kind_list) {
    svg.rect(lx, 8, 12, 12, attribute("fill", kind_colour(kind)));
    svg.text(lx + 16, 18, kind, " font-size=\"12\" fill=\"#222222\"");
    lx += 16 + monospace_width(char_count(kind), 12) + 14;
  }
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::string& planner = order[i];
    const double y = top + static_cast<double>(i) * row;
    const std::size_t total = trials.count(planner) ? trials.at(planner) : 0;
    svg.text(left - 8, y + 15, names(planner), " font-size=\"12\" fill=\"#222222\"", Anchor::end);
    svg.rect(left, y + 3, plot, row - 8, " fill=\"#f0f0f0\"");
    double x = left;
    std::size_t failed = 0;
    const auto it = failures.find(planner);
    if (it != failures.end()) {
      for (const auto& [kind, n] : it->second) {
        const double w = total ? plot * static_cast<double>(n) / static_cast<double>(total) : 0;
        svg.begin_group("failure-kind",
                        fmt::format("{}: {} {} of {} trials", names(planner), n, kind, total),
                        attribute("data-planner", planner) + attribute("data-kind", kind));
        svg.rect(x, y + 3, w, row - 8, attribute("fill", kind_colour(kind)));
        svg.end_group();
        x += w;
        failed += n;
      }
    }
    svg.text(left + plot + 6, y + 15, fmt::format("{} / {}", failed, total),
             " font-size=\"11\" fill=\"#444444\"");
  }
  svg.text(left, height - 8, "share of the planner's trials that failed, by kind",
           " font-size=\"10\" fill=\"#555555\"");
  return svg.str();
}

}  // namespace lipbench::report
