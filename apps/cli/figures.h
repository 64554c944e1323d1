// `--svg FILE` of sd, zubov and simulate: the command's figure drawn by gnuplot
// (lib/svg_plot.h). sd and simulate draw the result their command printed; zubov's recomputes
// it from the command's options through the same library calls. Each does nothing without a
// path, else writes FILE atomically and prints nothing, so that --json keeps stdout to itself.
#pragma once

#include <optional>
#include <string>

#include "apps/cli/common.h"
#include "solvers/domain/domain.h"
#include "solvers/gfl/simulation_report.h"
#include "solvers/methods/zubov_lyapunov.h"

namespace lyapkit::cli {

// Fig. 2 analogue: the built-in's traced domain (its TRM boundary in the box, ω_cr practical
// marked), of the parameters' X_c `xc`. Throws Error if the domain has no ω_cr.
void write_sd_figure(const std::string& path, const TracedDomain& traced, double xc);
// Fig. 7 analogue: the Zubov region {V^(M) < c} over the exact (TRM) domain.
// `prove`: the region at the certified level (solvers/certify/certify.h), else at the sampled one.
void write_zubov_figure(const std::string& path, const CommonOptions& common,
                        const std::optional<double>& rf_ohm, const ZubovLyapunovOptions& options,
                        bool prove);
// Fig. 10/11 analogue: δ, ω and U_c against time, with the fault and LVRT flags.
void write_simulate_figure(const std::string& path, const SimulationReport& report);

}  // namespace lyapkit::cli
