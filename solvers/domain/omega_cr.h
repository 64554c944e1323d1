// Critical PLL frequency ω_cr from the TRM domain (SPEC §2, Fig. 2): below a strict ω_cr
// every state settles on some SEP; below a practical one every line's LOS fraction is under a
// tolerance. Each line ω = c is cut by the traced stable manifolds into arcs of known fate
// (StabilityDomain::line): the LOS fraction is the LOS arcs' share of one 2π period, with no
// grid in δ, and every reported LOS witness has been simulated. Every LOS arc the tracing finds
// counts, however thin (issue 21): a thin one is excluded only when its simulated centre
// settles (tracing error), and every thin arc is reported with its simulated fate.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "solvers/domain/trm.h"

namespace lyapkit {

// Most lines one scan may cover (the lines' simulations bound sd's run time).
inline constexpr long kMaxScanLines = 4000;
// Most thin LOS arcs simulated per line; the others count as LOS unsimulated.
inline constexpr int kMaxThinArcSimulations = 32;

struct OmegaCrOptions {
  double step = 0.5;                // rad/s between scanned lines, from the box bottom upward
  std::optional<double> omega_top;  // rad/s, highest line scanned (default: the box top)
  double los_tolerance = 0.01;      // LOS fraction allowed below the practical ω_cr
  // rad; an LOS arc narrower than this is thin: its centre is simulated, and it is excluded as
  // tracing error only when that settles (0: no arc is thin, every LOS arc counts unsimulated)
  double zero_gap = 1e-6;
  double refine_tol = 1e-3;  // rad/s, bisection of each bracket

  // Throws Error("WHERE: FIELD ...", with units) when an option is out of range.
  void validate(const char* where) const;
  // Throws Error("WHERE: step ...") when the lines from omega_lo + step to the top of
  // [omega_lo, omega_hi] (rad/s, the TRM box) exceed kMaxScanLines.
  void check_scan_lines(const char* where, double omega_lo, double omega_hi) const;
};

// An LOS arc of a line narrower than OmegaCrOptions::zero_gap, and the simulated fate of its
// centre (empty beyond kMaxThinArcSimulations on the line: then it counts unsimulated).
struct ThinLosArc {
  double lo, hi;  // rad, absolute δ on the line
  std::optional<Outcome> centre;
  // Counts as LOS unless its centre was simulated and settles (then it is tracing error).
  bool counted() const { return !centre || !centre->settled; }
};

struct LineLos {
  double omega;           // rad/s
  double fraction = 0;    // LOS share of one 2π period of δ (excluded thin arcs left out)
  double widest_gap = 0;  // rad, widest LOS arc on the line (per period)
  double gap_center = 0;  // rad, absolute δ at its centre (an LOS witness)
  // The witness's simulated fate (when the line has LOS): loses synchronism.
  std::optional<Outcome> witness;
  std::vector<ThinLosArc> thin_arcs;  // every thin LOS arc of the line, counted or not
  int simulations = 0;                // trajectories simulated for this line
};

struct OmegaCrResult {
  std::optional<double> strict;     // rad/s; no counted LOS arc on any line below it
  std::optional<double> practical;  // rad/s; LOS fraction < tolerance on every line below it
  // [highest line without LOS, lowest line with LOS above it]; a side is empty when there is
  // no such line (strict = null: LOS on the lowest line already).
  std::optional<double> strict_bracket[2], practical_bracket[2];
  std::vector<LineLos> lines;
  int simulations = 0;  // trajectories simulated in the scan and the bisections
};

// LOS on one line ω = omega of the domain (fraction: of one period of the first state); the
// centre of every LOS arc narrower than zero_gap (rad) is simulated (thin_arcs). Throws
// Error for a non-finite omega, a zero_gap outside [0, 0.01) rad, or a domain whose first state
// is not periodic.
LineLos line_los(const StabilityDomain& domain, double omega, double zero_gap = 1e-6);

// Scans the lines and bisects both brackets; validates options against the domain's box. Throws
// Error as line_los for a domain whose first state is not periodic.
OmegaCrResult omega_cr(const StabilityDomain& domain, const OmegaCrOptions& options = {});

// Why a figure of `cr` is null (LOS on the lowest scanned line already: no strict, or no
// practical ω_cr, with that line's ω and LOS fraction); empty when both figures exist.
std::string omega_cr_note(const OmegaCrResult& cr, const OmegaCrOptions& options);
// The rule that decides whether a thin LOS arc counts (options.zero_gap), for reports.
std::string thin_los_note(const OmegaCrOptions& options);
// The fields of `sd --json` (and Python's sd) on the thin arcs and the null figures, as the text
// of one JSON object: omega_cr_note (null when empty), thin_los_arcs (every line's thin arcs:
// omega, lo, hi, width, delta = the centre, simulated, counted, and for a simulated centre
// settled, slips, fate), thin_los_width (zero_gap, rad) and thin_los_note.
std::string thin_los_json(const OmegaCrResult& cr, const OmegaCrOptions& options);

}  // namespace lyapkit
