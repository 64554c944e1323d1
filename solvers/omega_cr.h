// Critical PLL frequency ω_cr from the TRM domain (SPEC §2, Fig. 2): below a strict ω_cr
// every state settles on some SEP; below a practical one every line's LOS fraction is under a
// tolerance. Uses periodicity: the basins of all SEPs are 2π shifts of A, so the LOS fraction
// of the line ω = c is 1 − |A ∩ {ω = c}| / 2π, exactly, with no grid in δ.
#pragma once

#include <optional>
#include <vector>

#include "solvers/trm.h"

namespace lyapkit {

struct OmegaCrOptions {
  double step = 0.5;                // rad/s between scanned lines, from the box bottom upward
  std::optional<double> omega_top;  // rad/s, highest line scanned (default: the box top)
  double los_tolerance = 0.01;      // LOS fraction allowed below the practical ω_cr
  double zero_gap = 1e-6;           // rad; LOS gaps narrower than this are tracing error
  double refine_tol = 1e-3;         // rad/s, bisection of each bracket
};

struct LineLos {
  double omega;                    // rad/s
  std::optional<double> fraction;  // empty when A's slice reaches the box edge (clipped)
  double widest_gap = 0;           // rad, widest LOS interval on the line (per period)
  double gap_center = 0;           // rad, absolute δ at its centre (an LOS witness)
};

struct OmegaCrResult {
  std::optional<double> strict;     // rad/s; no LOS state on any line below it
  std::optional<double> practical;  // rad/s; LOS fraction < tolerance on every line below it
  // [highest line without LOS, lowest line with LOS above it]; a side is empty when there is
  // no such line (strict = null: LOS on the lowest line already).
  std::optional<double> strict_bracket[2], practical_bracket[2];
  std::vector<LineLos> lines;
  int clipped_lines = 0;
};

// LOS on one line ω = omega of the domain.
LineLos line_los(const StabilityDomain& domain, double omega, double zero_gap = 1e-6);

OmegaCrResult omega_cr(const StabilityDomain& domain, const OmegaCrOptions& options = {});

}  // namespace lyapkit
