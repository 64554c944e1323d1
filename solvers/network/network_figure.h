// The Fig. 13 analogue as an SVG document drawn by gnuplot (lib/svg_plot.h): δ_c, ω_c, |U| and
// P at the converter bus over time, one line per run (the three reset controls).
#pragma once

#include <string>
#include <vector>

#include "solvers/network/multi_machine.h"

namespace lyapkit {

struct FigureRun {
  std::string label;  // legend entry ("none", "omega", "omega-delta")
  std::vector<NetworkTraceRow> trace;
};

// Four stacked panels sharing the time axis; `title` is printed on top. Throws Error("network
// figure: ...") if a run has an empty trace or gnuplot is missing or fails (render_svg_plot).
std::string network_figure_svg(const std::vector<FigureRun>& runs, const std::string& title);

}  // namespace lyapkit
