// `--svg FILE` of sd, zubov and simulate: the command's figure drawn by gnuplot
// (lib/svg_plot.h). Each writer recomputes what it draws from the command's options through
// the same library calls as the command (the commands' results stay private to their run()),
// does nothing without a path, else writes FILE atomically and prints nothing, so that --json keeps
// stdout to itself.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "apps/cli/common.h"
#include "solvers/domain/omega_cr.h"
#include "solvers/domain/trm.h"
#include "solvers/gfl/simulation.h"
#include "solvers/methods/zubov_lyapunov.h"

namespace lyapkit::cli {

// Adds --svg FILE to `command`; the path is empty unless given.
std::shared_ptr<std::string> add_svg_option(CLI::App& command, const std::string& help);

// Fig. 2 analogue: the TRM boundary of the SEP's domain in its box, ω_cr (practical) marked.
void write_sd_figure(const std::string& path, const CommonOptions& common,
                     const TrmOptions& trm_options, const OmegaCrOptions& omega_options);
// Fig. 7 analogue: the Zubov region {V^(M) < c} over the exact (TRM) domain.
// `prove`: the region at the certified level (solvers/certify/certify.h), else at the sampled one.
void write_zubov_figure(const std::string& path, const CommonOptions& common,
                        const std::optional<double>& rf_ohm, const ZubovLyapunovOptions& options,
                        bool prove);
// Fig. 10/11 analogue: δ, ω and U_c against time, with the fault and LVRT flags.
void write_simulate_figure(const std::string& path, const CommonOptions& common,
                           const SimulationOptions& options, const ZubovLyapunovOptions& trigger,
                           TriggerRegion region);

}  // namespace lyapkit::cli
