// The --svg figures of sd, zubov and simulate (apps/cli/figures.h).
#include "apps/cli/figures.h"

#include <fmt/format.h>

#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/svg_plot.h"
#include "lib/units.h"
#include "solvers/gfl/reset_trigger.h"

namespace lyapkit::cli {

namespace {

// One series per traced branch of the domain's boundary, in absolute (δ, ω).
void add_boundary(const StabilityDomain& domain, PlotPanel& panel) {
  for (const ManifoldBranch& b : domain.boundary()) {
    PlotSeries s{fmt::format("W^s(UEP {:.3f} rad), branch {:+d}",
                             domain.ueps()[b.uep_index][0] + 2 * kPi * b.uep_shift, b.side),
                 {},
                 {}};
    for (const Vec2& x : b.points)
      if (domain.box().contains(x)) {
        s.x.push_back(x[0]);
        s.y.push_back(x[1]);
      }
    if (!s.x.empty()) panel.series.push_back(std::move(s));
  }
}

PlotSeries horizontal(const std::string& label, double omega, const Box& box) {
  return {label, {box.delta_lo, box.delta_hi}, {omega, omega}};
}

void write(const std::string& path, const SvgPlot& plot, const std::string& figure) {
  write_file_atomically(path, render_svg_plot(plot, figure), "--svg");
}

}  // namespace

void write_sd_figure(const std::string& path, const TracedDomain& traced, double xc) {
  if (path.empty()) return;
  if (!traced.omega_cr)
    throw Error(
        "sd --svg: the figure marks omega_cr, which this domain has not (its first state "
        "is not periodic)");
  const StabilityDomain& domain = traced.domain;
  const std::optional<double>& omega_cr = traced.omega_cr->practical;
  PlotPanel panel{"ω (rad/s)", {}};
  add_boundary(domain, panel);
  if (omega_cr)
    panel.series.push_back(horizontal(fmt::format("ω_cr = {:.3f} rad/s (LOS < {:g}%)", *omega_cr,
                                                  100 * traced.omega.los_tolerance),
                                      *omega_cr, domain.box()));
  SvgPlot plot{fmt::format("Stability domain of the SEP {:.4f} rad (TRM), X_c = {:g} p.u.",
                           domain.sep()[0], xc),
               "δ (rad)",
               {panel}};
  plot.panel_height = 500;
  write(path, plot, "sd figure");
}

void write_zubov_figure(const std::string& path, const CommonOptions& common,
                        const std::optional<double>& rf_ohm, const ZubovLyapunovOptions& options,
                        bool prove) {
  if (path.empty()) return;
  const GflModel model(load_params(common, rf_ohm, "zubov"));
  const ZubovLyapunov built = build_zubov_lyapunov(gfl_scenario(model), options, "zubov");
  const StabilityDomain domain = trm(gfl_scenario(model), TrmOptions{});
  PlotPanel panel{"ω (rad/s)", {}};
  add_boundary(domain, panel);
  // The certified level (the decision), or with `prove` false the sampled one, labelled so.
  std::optional<double> c = built.level.c;
  if (c && prove) {
    CertifyOptions co;
    co.estimate_cct = false;
    c = certify(gfl_scenario(model), built.zu.V, *c, co).c_certified;
  }
  if (c) {
    CriticalLevelOptions lo;
    lo.rays = options.level_search(gfl_scenario(model)).rays;
    PlotSeries region{fmt::format("Zubov V^({}) < c = {:.4f} ({})", options.degree, *c,
                                  prove ? "certified" : "sampled, not proved"),
                      {},
                      {}};
    for (const Eigen::Vector2d& x : sublevel_boundary(built.zu.V, *c, lo)) {
      region.x.push_back(model.sep_delta() + x[0]);
      region.y.push_back(x[1]);
    }
    panel.series.push_back(std::move(region));
  }
  SvgPlot plot{fmt::format("Zubov region (M = {}, φ = ({:g}, {:g}, {:g})) over the exact domain",
                           options.degree, built.phi[0], built.phi[1], built.phi[2]),
               "δ (rad)",
               {panel}};
  plot.panel_height = 500;
  write(path, plot, "zubov figure");
}

void write_simulate_figure(const std::string& path, const SimulationReport& report) {
  if (path.empty()) return;
  const SimulationOptions& options = report.options;
  const SimulationResult& r = report.result;
  const struct {
    const char* label;
    double TraceRow::*value;
  } panels[] = {{"δ (rad)", &TraceRow::delta},
                {"ω (rad/s)", &TraceRow::omega},
                {"U_c (p.u.)", &TraceRow::uc}};
  SvgPlot plot{fmt::format("PLL reset {}, fault at {:g} s for {:g} s: {}",
                           reset_mode_name(options.reset.mode), options.fault_start,
                           options.fault_duration, r.outcome),
               "t (s)",
               {}};
  for (const auto& p : panels) {
    PlotSeries s{fmt::format("reset {}", reset_mode_name(options.reset.mode)), {}, {}};
    for (const TraceRow& row : r.trace) {
      s.x.push_back(row.t);
      s.y.push_back(row.*(p.value));
    }
    plot.panels.push_back({p.label, {std::move(s)}});
  }
  write(path, plot, "simulate figure");
}

}  // namespace lyapkit::cli
