// lib/svg_plot.h: figures drawn by gnuplot's svg terminal come back as complete SVG documents
// holding every series, and bad input or a missing gnuplot is one clear Error.
#include "lib/svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "tests/expect_error.h"
#include "tests/svg_check.h"

namespace lyapkit {
namespace {

PlotSeries line(const std::string& label, size_t points, double slope) {
  PlotSeries s{label, {}, {}};
  for (size_t i = 0; i < points; ++i) {
    s.x.push_back(static_cast<double>(i) / points);
    s.y.push_back(slope * s.x.back());
  }
  return s;
}

SvgPlot two_panels() {
  SvgPlot plot;
  plot.title = "two panels";
  plot.x_label = "t (s)";
  plot.panels = {{"U (p.u.)", {line("first", 50, 1), line("second", 50, 2)}},
                 {"ω (rad/s)", {line("first", 50, -1), line("second", 50, 3)}}};
  return plot;
}

TEST(SvgPlot, DrawsEveryPanelAndSeriesAsOneWellFormedSvg) {
  const std::string svg = render_svg_plot(two_panels(), "test figure");
  const test::XmlCheck xml = test::check_xml(svg);
  EXPECT_EQ(xml.error, "");
  EXPECT_EQ(xml.root, "svg");
  EXPECT_NE(test::check_xml(svg.substr(0, svg.size() / 2)).error, "");  // the check can fail
  EXPECT_EQ(test::gnuplot_series(svg), 4u);                             // 2 panels x 2 series
  for (const char* text : {"two panels", "t (s)", "U (p.u.)", "ω (rad/s)", "first", "second"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
}

TEST(SvgPlot, EscapesTitlesForGnuplotAndXml) {
  SvgPlot plot = two_panels();
  plot.title = "a \"quoted\" \\ path <&> 'x'";
  const std::string svg = render_svg_plot(plot, "test figure");
  EXPECT_EQ(test::check_xml(svg).error, "");
  EXPECT_NE(svg.find("quoted"), std::string::npos);
}

TEST(SvgPlot, LeavesOutPointsWithinHalfAPixel) {
  SvgPlot plot;
  plot.x_label = "x";
  plot.panels = {{"y", {line("dense", 100000, 1)}}};
  const std::string svg = render_svg_plot(plot, "test figure");
  // Written in full, 1e5 points take > 1 MB; a line across 900 px needs ~1800 half-pixel steps.
  constexpr size_t kReducedBytes = 150000;
  EXPECT_LT(svg.size(), kReducedBytes);
  EXPECT_EQ(test::check_xml(svg).error, "");
}

TEST(SvgPlot, RejectsBadSeriesNamingTheFigure) {
  SvgPlot plot = two_panels();
  plot.panels[1].series[0].y.pop_back();
  test::expect_error([&] { render_svg_plot(plot, "test figure"); },
                     "test figure: series 'first' of panel 'ω (rad/s)' needs as many x as y");
  plot = two_panels();
  plot.panels[0].series[1].y[3] = NAN;
  test::expect_error([&] { render_svg_plot(plot, "test figure"); }, "has a non-finite point");
  plot.panels.clear();
  test::expect_error([&] { render_svg_plot(plot, "test figure"); },
                     "test figure: the plot has no panel");
  plot = two_panels();
  plot.panels[0].series.clear();
  test::expect_error([&] { render_svg_plot(plot, "test figure"); }, "has no series");
}

TEST(SvgPlot, MissingGnuplotIsOneClearError) {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", "/nonexistent", 1);
  test::expect_error([] { render_svg_plot(two_panels(), "test figure"); },
                     "test figure: gnuplot is not installed");
  setenv("PATH", path.c_str(), 1);
}

}  // namespace
}  // namespace lyapkit
