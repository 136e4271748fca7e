// The SVG writer: documents are well-formed XML whatever the text (markup characters, control
// characters, UTF-8), numbers are written compactly, long labels are cut on code points.

#include "report/svg.h"

#include <gtest/gtest.h>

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

TEST(Truncate, CutsOnCodePointsWithAnEllipsis) {
  EXPECT_EQ(truncate("abcdef", 6), "abcdef");
  EXPECT_EQ(truncate("abcdef", 4), "abc…");
  EXPECT_EQ(truncate("ääää", 3), "ää…");
  EXPECT_EQ(truncate("abc", 0), "");
  EXPECT_EQ(char_count("✗ ok"), 4u);
}

}  // namespace
}  // namespace lipbench::report
