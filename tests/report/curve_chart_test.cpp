// Curve charts of a sweep: well-formed XML with one curve per method and one point per value,
// each carrying its value and interval, drawn inside the plot.

#include "report/curve_chart.h"

#include <gtest/gtest.h>

#include "tests/report/report_test_support.h"

namespace lipbench::report {
namespace {

using testing::parse_xml;

CurveChart two_methods() {
  CurveChart chart;
  chart.title = "Success rate (whiskers: 95 % Wilson)";
  chart.x_label = "name_noise rate";
  chart.metric = "success_rate";
  chart.curves.push_back(
      {"lip-llm", {{0, 0.9, {0.8, 0.95}}, {0.1, 0.85, {0.75, 0.91}}, {0.2, 0.6, {0.5, 0.7}}}});
  chart.curves.push_back(
      {"my<plugin>", {{0, 1, {0.9, 1}}, {0.1, 0.2, {0.1, 0.35}}, {0.2, 0, {0, 0.05}}}});
  return chart;
}

TEST(CurveChart, OnePointPerMethodAndValueWithItsValueAndInterval) {
  const CurveChart chart = two_methods();
  const auto summary = parse_xml(curve_chart(chart), "curves.svg");
  ASSERT_TRUE(summary.ok) << summary.error;
  EXPECT_EQ(summary.root, "svg");
  EXPECT_EQ(summary.find("svg", "curve-chart").size(), 1u);
  const auto panel = summary.find("g", "chart");
  ASSERT_EQ(panel.size(), 1u);
  EXPECT_EQ(panel[0].data["data-metric"], "success_rate");
  const auto curves = summary.find("g", "curve");
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[0].data["data-method"], "lip-llm");
  EXPECT_EQ(curves[1].data["data-method"], "my<plugin>");
  EXPECT_EQ(summary.find("path", "curve-line").size(), 2u);

  const auto points = summary.find("g", "point");
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(summary.find("g", "interval").size(), 6u);
  std::size_t i = 0;
  for (const auto& curve : chart.curves) {
    for (const auto& p : curve.points) {
      const auto& data = points[i++].data;
      EXPECT_EQ(data["data-method"], curve.method);
      EXPECT_DOUBLE_EQ(std::stod(data["data-x"].get<std::string>()), p.x);
      EXPECT_DOUBLE_EQ(std::stod(data["data-y"].get<std::string>()), p.y);
      EXPECT_DOUBLE_EQ(std::stod(data["data-lower"].get<std::string>()), p.interval.lower);
      EXPECT_DOUBLE_EQ(std::stod(data["data-upper"].get<std::string>()), p.interval.upper);
    }
  }
}

TEST(CurveChart, TheLineRunsThroughThePointsInsideThePlot) {
  CurveChart chart;
  chart.metric = "spl";
  chart.x_label = "edge_drop rate";
  chart.curves.push_back({"roco", {{0, 1, {1, 1}}, {0.5, 0.5, {0.4, 0.6}}, {1, 0, {0, 0}}}});
  const std::string svg = curve_chart(chart);
  // Plot: x from 56 to 576 px for rates 0..1, y from 270 (0) up to 50 (1).
  EXPECT_NE(svg.find("d=\"M56 50 L316 160 L576 270\""), std::string::npos) << svg;
  ASSERT_TRUE(parse_xml(svg).ok);
}

TEST(CurveChart, ASingleValueAndNoCurvesStillDraw) {
  CurveChart chart;
  chart.curves.push_back({"lip-llm", {{0.3, 0.5, {0.2, 0.8}}}});
  const auto one = parse_xml(curve_chart(chart), "one.svg");
  ASSERT_TRUE(one.ok) << one.error;
  EXPECT_EQ(one.find("g", "point").size(), 1u);
  const auto none = parse_xml(curve_chart(CurveChart{}), "none.svg");
  ASSERT_TRUE(none.ok) << none.error;
  EXPECT_TRUE(none.find("g", "point").empty());
}

}  // namespace
}  // namespace lipbench::report
