// The SVG writer: documents are well-formed XML whatever the text (markup characters, control
// characters, UTF-8), numbers are written compactly, long labels are cut on code points.

#include "report/svg.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tests/report/report_test_support.h"
#include "util/xml.h"

namespace lipbench::report {
namespace {

using testing::parse_xml;

TEST(XmlEscape, ReplacesMarkupAndDropsControlCharacters) {
  EXPECT_EQ(xml_escape("a<b>&\"c\"'d'"), "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39;");
  EXPECT_EQ(xml_escape(std::string("x\x01y\tz\n", 7)), "xy\tz\n");
  EXPECT_EQ(xml_escape("Größe ✓"), "Größe ✓");
}

TEST(Svg, HostileTextGivesAWellFormedDocument) {
  Svg svg(200, 100, "test-picture", "label with <tags> & \"quotes\"");
  svg.begin_group("group one", "tooltip </g> & ' \x02", attribute("data-x", "<1>"));
  svg.rect(1, 2, 30, 40, " fill=\"#ff0000\"", 3);
  svg.line(0, 0, 10, 10, " stroke=\"#000000\"");
  svg.path("M 0 0 L 5 5 Z", " fill=\"none\"");
  svg.text(5, 20, "]]> <![CDATA[ &amp; ✗", " font-size=\"12\"", Anchor::middle);
  svg.end_group();
  const auto summary = parse_xml(svg.str(), "picture.svg");
  ASSERT_TRUE(summary.ok) << summary.error << "\n" << svg.str();
  EXPECT_EQ(summary.root, "svg");
  ASSERT_EQ(summary.find("g", "group one").size(), 1u);
  EXPECT_EQ(summary.find("g", "group one")[0].data.value("data-x", ""), "<1>");
}

TEST(Svg, UnbalancedGroupsAreProgrammerErrors) {
  Svg svg(10, 10, "x", "x");
  EXPECT_THROW(svg.end_group(), std::logic_error);
  svg.begin_group("g");
  EXPECT_THROW(svg.str(), std::logic_error);
  EXPECT_THROW(Svg(0, 10, "x", "x"), std::invalid_argument);
}

TEST(Number, AtMostTwoDecimalsWithoutTrailingZeros) {
  EXPECT_EQ(number(12.5), "12.5");
  EXPECT_EQ(number(3), "3");
  EXPECT_EQ(number(1.006), "1.01");
  EXPECT_EQ(number(-0.001), "0");
  EXPECT_THROW(number(std::nan("")), std::invalid_argument);
}

TEST(Number, WritesWhatFmtsTwoDecimalFormatWritesForEveryValue) {
  // The former definition: fmt's "{:.2f}" with the trailing zeros and point cut.
  const auto formatted = [](double value) {
    std::string s = fmt::format("{:.2f}", value);
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s == "-0" ? std::string("0") : s;
  };
  std::vector<double> values = {0.0,
                                -0.0,
                                0.005,
                                0.015,
                                0.125,
                                -0.125,
                                2.675,
                                1e300,
                                -1e300,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::lowest(),
                                std::numeric_limits<double>::denorm_min()};
  // Exact ties of the third decimal (k/8, k/16) and their neighbours.
  for (int k = -4000; k <= 4000; ++k) {
    values.push_back(k / 8.0);
    values.push_back(k / 16.0);
    values.push_back(std::nextafter(k / 16.0, 1e9));
    values.push_back(k * 0.005);
  }
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> coordinate(-2000, 2000);
  for (int i = 0; i < 20000; ++i) values.push_back(coordinate(random));
  for (const double v : values) EXPECT_EQ(number(v), formatted(v)) << fmt::format("{:.17g}", v);
}

TEST(XmlEscape, CopiesRunsBetweenEscapesAsTheyAre) {
  EXPECT_EQ(xml_escape(""), "");
  EXPECT_EQ(xml_escape("plain text"), "plain text");
  EXPECT_EQ(xml_escape("&"), "&amp;");
  EXPECT_EQ(xml_escape(std::string("\x01\x02", 2)), "");
  EXPECT_EQ(xml_escape("ab\x1f<cd>\x7f&&ef'"), "ab&lt;cd&gt;\x7f&amp;&amp;ef&#39;");
}

TEST(Truncate, CutsOnCodePointsWithAnEllipsis) {
  EXPECT_EQ(truncate("abcdef", 6), "abcdef");
  EXPECT_EQ(truncate("abcdef", 4), "abc…");
  EXPECT_EQ(truncate("ääää", 3), "ää…");
  EXPECT_EQ(truncate("abc", 0), "");
  EXPECT_EQ(char_count("✗ ok"), 4u);
}

}  // namespace
}  // namespace lipbench::report
