#include "solvers/network/network_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "lib/error.h"

namespace lyapkit {

namespace {

constexpr double kWidth = 720, kPanelHeight = 150, kLeft = 70, kRight = 20, kTop = 40, kGap = 30;
const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};

struct Panel {
  const char* label;
  double (*value)(const NetworkTraceRow&);
};

const Panel kPanels[] = {
    {"delta_c (rad)", [](const NetworkTraceRow& r) { return r.delta; }},
    {"omega_c (rad/s)", [](const NetworkTraceRow& r) { return r.omega; }},
    {"U (p.u.)", [](const NetworkTraceRow& r) { return r.u; }},
    {"P (p.u.)", [](const NetworkTraceRow& r) { return r.p; }},
};

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string network_figure_svg(const std::vector<FigureRun>& runs, const std::string& title) {
  double t_end = 0;
  for (const FigureRun& run : runs) {
    if (run.trace.empty()) throw Error("network figure: run '" + run.label + "' has no trace");
    t_end = std::max(t_end, run.trace.back().t);
  }
  if (!(t_end > 0)) throw Error("network figure: the traces must span a positive time");
  const size_t count = std::size(kPanels);
  const double height = kTop + count * (kPanelHeight + kGap) + 20;
  const double plot_w = kWidth - kLeft - kRight;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} "
      "{1}\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" "
      "fill=\"white\"/>\n<text x=\"{2}\" y=\"20\" font-size=\"13\">{3}</text>\n",
      kWidth, height, kLeft, escape(title));
  for (size_t i = 0; i < runs.size(); ++i)
    svg += fmt::format("<text x=\"{}\" y=\"34\" fill=\"{}\">{}</text>\n", kLeft + 150 * i,
                       kColours[i % std::size(kColours)], escape("— reset " + runs[i].label));
  for (size_t k = 0; k < count; ++k) {
    const Panel& panel = kPanels[k];
    double lo = INFINITY, hi = -INFINITY;
    for (const FigureRun& run : runs)
      for (const NetworkTraceRow& row : run.trace)
        lo = std::min(lo, panel.value(row)), hi = std::max(hi, panel.value(row));
    if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
    const double top = kTop + k * (kPanelHeight + kGap) + 10;
    auto x_of = [&](double t) { return kLeft + plot_w * t / t_end; };
    auto y_of = [&](double v) { return top + kPanelHeight * (hi - v) / (hi - lo); };
    svg += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n"
        "<text x=\"5\" y=\"{}\">{}</text>\n<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:.3g}"
        "</text>\n<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:.3g}</text>\n",
        kLeft, top, plot_w, kPanelHeight, top - 3, escape(panel.label), kLeft - 4, top + 10, hi,
        kLeft - 4, top + kPanelHeight, lo);
    for (size_t i = 0; i < runs.size(); ++i) {
      svg += fmt::format("<polyline fill=\"none\" stroke-width=\"1.2\" stroke=\"{}\" points=\"",
                         kColours[i % std::size(kColours)]);
      // Points closer than half a pixel to the last one drawn add nothing visible.
      double last_x = -1, last_y = -1;
      for (size_t n = 0; n < runs[i].trace.size(); ++n) {
        const double x = x_of(runs[i].trace[n].t), y = y_of(panel.value(runs[i].trace[n]));
        if (n + 1 < runs[i].trace.size() && std::abs(x - last_x) < 0.5 &&
            std::abs(y - last_y) < 0.5)
          continue;
        svg += fmt::format("{:.1f},{:.1f} ", x, y);
        last_x = x, last_y = y;
      }
      svg += "\"/>\n";
    }
  }
  const double bottom = kTop + count * (kPanelHeight + kGap) - kGap + 10;
  for (int tick = 0; tick <= 5; ++tick) {
    const double t = t_end * tick / 5.0;
    svg += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:.3g}</text>\n",
                       kLeft + plot_w * tick / 5.0, bottom + 14, t);
  }
  svg += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">t (s)</text>\n</svg>\n",
                     kWidth - kRight, bottom + 28);
  return svg;
}

}  // namespace lyapkit
