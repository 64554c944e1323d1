// Critical PLL frequency ω_cr from the TRM domain (SPEC §2, Fig. 2): below a strict ω_cr
// every state settles on some SEP; below a practical one every line's LOS fraction is under a
// tolerance. Each line ω = c is cut by the traced stable manifolds into arcs of known fate
// (StabilityDomain::line): the LOS fraction is the LOS arcs' share of one 2π period, with no
// grid in δ, and every reported LOS witness has been simulated.
#pragma once

#include <optional>
#include <vector>

#include "solvers/trm.h"

namespace lyapkit {

// Most lines one scan may cover (the lines' simulations bound sd's run time).
inline constexpr long kMaxScanLines = 4000;

struct OmegaCrOptions {
  double step = 0.5;                // rad/s between scanned lines, from the box bottom upward
  std::optional<double> omega_top;  // rad/s, highest line scanned (default: the box top)
  double los_tolerance = 0.01;      // LOS fraction allowed below the practical ω_cr
  double zero_gap = 1e-6;           // rad; LOS arcs narrower than this in total are tracing error
  double refine_tol = 1e-3;         // rad/s, bisection of each bracket

  // Throws Error naming the field (with units) when an option is out of range, or when the
  // lines from omega_lo + step to the top of [omega_lo, omega_hi] (rad/s) exceed kMaxScanLines.
  void validate(double omega_lo, double omega_hi) const;
};

struct LineLos {
  double omega;           // rad/s
  double fraction = 0;    // LOS share of one 2π period of δ
  double widest_gap = 0;  // rad, widest LOS arc on the line (per period)
  double gap_center = 0;  // rad, absolute δ at its centre (an LOS witness)
  // The witness's simulated fate (when the line has LOS): loses synchronism.
  std::optional<Outcome> witness;
  int simulations = 0;  // trajectories simulated for this line
};

struct OmegaCrResult {
  std::optional<double> strict;     // rad/s; no LOS state on any line below it
  std::optional<double> practical;  // rad/s; LOS fraction < tolerance on every line below it
  // [highest line without LOS, lowest line with LOS above it]; a side is empty when there is
  // no such line (strict = null: LOS on the lowest line already).
  std::optional<double> strict_bracket[2], practical_bracket[2];
  std::vector<LineLos> lines;
  int simulations = 0;  // trajectories simulated in the scan and the bisections
};

// LOS on one line ω = omega of the domain (fraction: of one period of the first state). Throws
// Error for a non-finite omega, a zero_gap outside [0, 0.01) rad, or a domain whose first state
// is not periodic.
LineLos line_los(const StabilityDomain& domain, double omega, double zero_gap = 1e-6);

// Scans the lines and bisects both brackets; validates options against the domain's box. Throws
// Error as line_los for a domain whose first state is not periodic.
OmegaCrResult omega_cr(const StabilityDomain& domain, const OmegaCrOptions& options = {});

}  // namespace lyapkit
