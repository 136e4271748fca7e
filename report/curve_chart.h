#pragma once
// Line charts of a metric against a swept parameter (docs/report.md, "Sweep report"): one curve
// per method through its points, each point with a whisker for its 95 % interval, on a y axis
// from 0 to 1 (success rate, SPL). Drawn with the report's SVG writer: no script, no library.

#include <string>
#include <vector>

#include "metrics/metrics.h"

namespace lipbench::report {

/// One point of a curve: the parameter's value, the metric and its interval.
struct CurvePoint {
  double x = 0;       ///< the swept value (a channel rate)
  double y = 0;       ///< the metric, in [0, 1]
  Interval interval;  ///< its 95 % interval, inside [0, 1]
};

/// The curve of one method, points in increasing x.
struct Curve {
  std::string method;  ///< planner name ("lip-llm")
  std::vector<CurvePoint> points;
  std::string name;  ///< how it is shown ("LiP-LLM", the records' planner_name); empty: method

  /// name, or method when name is empty.
  const std::string& shown() const { return name.empty() ? method : name; }
};

/// What a curve chart shows.
struct CurveChart {
  std::string title;    ///< above the plot, e.g. "Success rate (whiskers: 95 % Wilson)"
  std::string x_label;  ///< below the x axis, e.g. the channel name
  std::string metric;   ///< data-metric of the chart, e.g. "success_rate"
  std::vector<Curve> curves;
};

/// The chart as an SVG document (class "curve-chart", data-metric): an x axis spanning the
/// points' values (a unit span around a single value), a y axis from 0 to 1, and per method a
/// <g class="curve" data-method> holding its line (<path class="curve-line">) and one
/// <g class="point" data-method data-x data-y data-lower data-upper> per point, with its marker
/// and a <g class="interval"> whisker. Methods are coloured as in the bar charts (method_colour).
std::string curve_chart(const CurveChart& chart);

}  // namespace lipbench::report
