// Figures as SVG text, drawn by gnuplot's svg terminal (Debian package gnuplot-nox): panels
// stacked over a shared x axis, each holding its series as lines.
#pragma once

#include <string>
#include <vector>

namespace lyapkit {

// One line of a panel: x[i], y[i] pairs (same length, finite) and its legend text.
struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
};

// One panel; the y label carries the unit ("U (p.u.)").
struct PlotPanel {
  std::string y_label;
  std::vector<PlotSeries> series;
};

// A figure: a title, panels top to bottom sharing the x axis (labelled with its unit), and the
// size in pixels. The legend (series labels) is drawn on the first panel; series k has the
// same colour in every panel.
struct SvgPlot {
  std::string title;
  std::string x_label;
  std::vector<PlotPanel> panels;
  int width = 900;         // px
  int panel_height = 200;  // px per panel
};

inline constexpr double kGnuplotTimeout = 60.0;  // s, longest gnuplot may run

// Writes the data and a gnuplot script to a temporary folder, runs `gnuplot` from PATH there
// (no shell) and returns the SVG it wrote; the folder is removed. Throws Error("FIGURE: ...")
// naming `figure` when the plot has no panel or a series with no points, mismatched x/y or
// non-finite numbers, or when gnuplot is not installed, fails, or runs longer than
// kGnuplotTimeout.
std::string render_svg_plot(const SvgPlot& plot, const std::string& figure);

}  // namespace lyapkit
