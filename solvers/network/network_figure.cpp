#include "solvers/network/network_figure.h"

#include "lib/svg_plot.h"

namespace lyapkit {

namespace {

struct Panel {
  const char* label;
  double (*value)(const NetworkTraceRow&);
};

const Panel kPanels[] = {
    {"δ_c (rad)", [](const NetworkTraceRow& r) { return r.delta; }},
    {"ω_c (rad/s)", [](const NetworkTraceRow& r) { return r.omega; }},
    {"U (p.u.)", [](const NetworkTraceRow& r) { return r.u; }},
    {"P (p.u.)", [](const NetworkTraceRow& r) { return r.p; }},
};

}  // namespace

std::string network_figure_svg(const std::vector<FigureRun>& runs, const std::string& title) {
  SvgPlot plot;
  plot.title = title;
  plot.x_label = "t (s)";
  for (const Panel& panel : kPanels) {
    PlotPanel p{panel.label, {}};
    for (const FigureRun& run : runs) {
      PlotSeries s{"reset " + run.label, {}, {}};
      for (const NetworkTraceRow& row : run.trace) {
        s.x.push_back(row.t);
        s.y.push_back(panel.value(row));
      }
      p.series.push_back(std::move(s));
    }
    plot.panels.push_back(std::move(p));
  }
  return render_svg_plot(plot, "network figure");
}

}  // namespace lyapkit
