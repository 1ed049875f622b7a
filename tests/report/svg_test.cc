// svg_test.cc — The report's plotting kit: ticks, labels, escaping, decimation, and that
// what it writes is one well-formed SVG element.
#include "drivers/report/svg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace uavm::report {
namespace {

TEST(Svg, NiceTicksAreRoundAndCoverTheRange) {
  const std::vector<double> t = NiceTicks(1.93, 2.08, 3);
  ASSERT_FALSE(t.empty());
  for (double v : t) {
    EXPECT_GE(v, 1.93 - 1e-9);
    EXPECT_LE(v, 2.08 + 1e-9);
  }
  EXPECT_GE(t.size(), 2u) << "a 0.15 m range needs more than one tick";
  const std::vector<double> big = NiceTicks(-15, 15, 6);
  EXPECT_EQ(big.front(), -15);
  EXPECT_EQ(big.back(), 15);
  EXPECT_TRUE(NiceTicks(1, 1).empty());
  EXPECT_TRUE(NiceTicks(0, std::numeric_limits<double>::infinity()).empty());
}

TEST(Svg, TickLabelsShowTheStepsDigits) {
  EXPECT_EQ(TickLabel(2.0, 0.05), "2.00");
  EXPECT_EQ(TickLabel(2.0, 0.1), "2.0");
  EXPECT_EQ(TickLabel(-15.0, 5.0), "-15");
  EXPECT_EQ(TickLabel(0.25, 0.25), "0.25");
}

TEST(Svg, EscapesMarkup) {
  EXPECT_EQ(Escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
  EXPECT_EQ(Escape(std::string("x\x01y")), "xy");  // control characters are not XML
}

TEST(Svg, LongSeriesAreDecimatedWithTheirPeaks) {
  SvgCanvas c(400, 300);
  Plot p(&c, 50, 20, 300, 200, {0, 1, "t [s]"}, {-1, 2, "v"});
  std::vector<double> xs, ys;
  for (int i = 0; i < 100000; ++i) {
    xs.push_back(i / 100000.0);
    ys.push_back(i == 54321 ? 1.9 : std::sin(i * 1e-3));
  }
  p.Series(xs, ys, "#000", "v", 1.0, "", 400);
  const std::string svg = c.str();
  std::size_t points = 0;
  for (char ch : svg) points += ch == ',';
  EXPECT_LT(points, 500u);
  // The one-sample peak at 1.9 survives: its pixel row appears.
  char row[32];
  std::snprintf(row, sizeof row, ",%.1f", p.Y(1.9));
  EXPECT_NE(svg.find(row), std::string::npos);
}

TEST(Svg, OneRootElementWithItsNamespace) {
  SvgCanvas c(100, 50);
  c.Text(10, 10, "t < 5 s");
  const std::string s = c.str();
  EXPECT_EQ(s.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(s.find("t &lt; 5 s"), std::string::npos);
  EXPECT_EQ(s.substr(s.size() - 7), "</svg>\n");
}

}  // namespace
}  // namespace uavm::report
