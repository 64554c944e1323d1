// The Fig. 13 analogue as a self-contained SVG document: δ_c, ω_c, |U| and P at the converter
// bus over time, one line per run (the three reset controls). Plain SVG 1.1, no scripts.
#pragma once

#include <string>
#include <vector>

#include "solvers/network/multi_machine.h"

namespace lyapkit {

struct FigureRun {
  std::string label;  // legend entry ("none", "omega", "omega-delta")
  std::vector<NetworkTraceRow> trace;
};

// Four stacked panels sharing the time axis; `title` is printed on top. Throws Error if a run
// has an empty trace.
std::string network_figure_svg(const std::vector<FigureRun>& runs, const std::string& title);

}  // namespace lyapkit
