#include "report/curve_chart.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "metrics/tables.h"
#include "report/charts.h"
#include "report/svg.h"

namespace lipbench::report {

namespace {

// Layout [px].
constexpr double kLeft = 56;
constexpr double kRight = 24;
constexpr double kTop = 50;
constexpr double kPlotWidth = 520;
constexpr double kPlotHeight = 220;
constexpr double kBottom = 52;
constexpr double kMarkerRadius = 3.5;

/// A value for a data-* attribute: the shortest text that reads back as the same double.
std::string exact(double value) { return fmt::format("{}", value); }

/// Tick values of the x axis: at most 11 of the points' values, evenly picked, first and last
/// always among them.
std::vector<double> x_ticks(std::vector<double> xs) {
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  if (xs.size() <= 11) return xs;
  std::vector<double> ticks;
  const double stride = static_cast<double>(xs.size() - 1) / 10.0;
  for (int i = 0; i <= 10; ++i) {
    ticks.push_back(xs[static_cast<std::size_t>(std::lround(i * stride))]);
  }
  return ticks;
}

}  // namespace

std::string curve_chart(const CurveChart& chart) {
  std::vector<std::string> methods;
  std::vector<double> xs;
  for (const auto& curve : chart.curves) {
    methods.push_back(curve.method);
    for (const auto& p : curve.points) xs.push_back(p.x);
  }
  double x_min = xs.empty() ? 0.0 : *std::min_element(xs.begin(), xs.end());
  double x_max = xs.empty() ? 1.0 : *std::max_element(xs.begin(), xs.end());
  if (!(x_max > x_min)) {
    x_min -= 0.5;
    x_max += 0.5;
  }
  auto x_of = [&](double x) { return kLeft + (x - x_min) / (x_max - x_min) * kPlotWidth; };
  auto y_of = [&](double y) { return kTop + (1.0 - std::clamp(y, 0.0, 1.0)) * kPlotHeight; };

  // The legend: the methods in a row above the plot.
  std::vector<double> legend_x;
  double legend_end = kLeft;
  for (const auto& curve : chart.curves) {
    legend_x.push_back(legend_end);
    legend_end += 16 + monospace_width(char_count(curve.shown()), 12) + 14;
  }
  const double width = std::max(kLeft + kPlotWidth, legend_end) + kRight;
  const double height = kTop + kPlotHeight + kBottom;
  Svg svg(width, height, "curve-chart", chart.title + " against " + chart.x_label);
  svg.begin_group("chart", {}, attribute("data-metric", chart.metric));
  for (std::size_t m = 0; m < methods.size(); ++m) {
    svg.rect(legend_x[m], 8, 12, 12, attribute("fill", method_colour(methods[m], methods)));
    svg.text(legend_x[m] + 16, 18, chart.curves[m].shown(), " font-size=\"12\" fill=\"#222222\"");
  }
  svg.text(kLeft, kTop - 12, chart.title,
           " font-size=\"12\" font-weight=\"bold\" fill=\"#222222\"");

  for (double v : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    svg.line(kLeft, y_of(v), kLeft + kPlotWidth, y_of(v),
             v == 0 ? " stroke=\"#444444\"" : " stroke=\"#e0e0e0\"");
    svg.text(kLeft - 6, y_of(v) + 4, fmt::format("{:.2f}", v), " font-size=\"10\" fill=\"#444444\"",
             Anchor::end);
  }
  const double axis_y = kTop + kPlotHeight;
  for (double x : x_ticks(xs)) {
    svg.line(x_of(x), axis_y, x_of(x), axis_y + 4, " stroke=\"#444444\"");
    svg.text(x_of(x), axis_y + 16, fmt::format("{:.4g}", x), " font-size=\"10\" fill=\"#444444\"",
             Anchor::middle);
  }
  svg.text(kLeft + kPlotWidth / 2, axis_y + 38, chart.x_label, " font-size=\"12\" fill=\"#222222\"",
           Anchor::middle);

  for (const auto& curve : chart.curves) {
    const std::string colour = method_colour(curve.method, methods);
    svg.begin_group("curve", curve.shown(), attribute("data-method", curve.method));
    std::string d;
    for (const auto& p : curve.points) {
      d += fmt::format("{}{} {} ", d.empty() ? "M" : "L", number(x_of(p.x)), number(y_of(p.y)));
    }
    if (!d.empty()) {
      d.pop_back();
      svg.path(d, attribute("class", "curve-line") + attribute("stroke", colour) +
                      " stroke-width=\"2\" fill=\"none\"");
    }
    for (const auto& p : curve.points) {
      const double x = x_of(p.x), y = y_of(p.y);
      svg.begin_group("point",
                      fmt::format("{} at {:.4g}: {:.2f} [{:.2f}, {:.2f}]", curve.shown(), p.x, p.y,
                                  p.interval.lower, p.interval.upper),
                      attribute("data-method", curve.method) + attribute("data-x", exact(p.x)) +
                          attribute("data-y", exact(p.y)) +
                          attribute("data-lower", exact(p.interval.lower)) +
                          attribute("data-upper", exact(p.interval.upper)));
      svg.begin_group("interval");
      const std::string whisker = attribute("stroke", colour) + " stroke-width=\"1\"";
      svg.line(x, y_of(p.interval.lower), x, y_of(p.interval.upper), whisker);
      svg.line(x - 3, y_of(p.interval.lower), x + 3, y_of(p.interval.lower), whisker);
      svg.line(x - 3, y_of(p.interval.upper), x + 3, y_of(p.interval.upper), whisker);
      svg.end_group();
      const double r = kMarkerRadius;
      svg.path(
          fmt::format("M{} {} a{} {} 0 1 0 {} 0 a{} {} 0 1 0 {} 0 Z", number(x - r), number(y),
                      number(r), number(r), number(2 * r), number(r), number(r), number(-2 * r)),
          attribute("fill", colour) + " stroke=\"#ffffff\" stroke-width=\"1\"");
      svg.end_group();
    }
    svg.end_group();
  }
  svg.end_group();
  return svg.str();
}

}  // namespace lipbench::report
