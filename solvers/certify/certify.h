// Certified regions (issue 11): a proof in outward-rounded ball arithmetic (Arb) that every
// state of R = {x ∈ B : V(x) ≤ c} settles on the SEP, for a polynomial V in shifted
// coordinates and the TRUE post-fault dynamics of SPEC §1 eq. (3) (rigorous sin/cos, not the
// Taylor truncation):
//  (a) V > c on the whole boundary of B, a union of grid cells (the cells next to B are proved
//      V > c), so R is forward invariant while V decreases;
//  (b) V̇ < 0 on R outside a small box N around the SEP, by branch-and-bound: a box is
//      discarded when V > c on it, proved when V̇ < 0 on it, else split down to a minimum width;
//  (c) N lies in E = {W ≤ w0}, W = xᵀPx with AᵀP + PA = −I from the linearisation, on which
//      Ẇ ≤ −λmin(S)|x|² + 2|(P12, P22)| K |x|³ < 0 (S = −(AᵀP + PA) in balls; K bounds the
//      Taylor remainder, which only f2 has): trajectories that reach N stay in E and converge.
//      N is the box of E's shape, n_d ∝ 1/√P_dd (a square N fails for a stiff A: at K_p = 5,
//      P11/P22 ≈ 100 and boxes just outside a square N were not decided).
// Enclosures are centred forms (value at the box centre plus the derivative's enclosure times
// the half-width). The dynamics are certified with P_m = P_e sin(δ_s − θ1) at the double δ_s
// (so the SEP is exactly the origin); `pm_defect` bounds the change of P_m that this makes.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "lib/poly/polynomial.h"
#include "solvers/certify/certify_options.h"
#include "solvers/flow/ecct.h"

namespace lyapkit {

// A box of the proof, shifted coordinates: x1 ∈ centre[0] ± width[0]/2 (rad), x2 likewise (rad/s).
struct CertifyBox {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero(), width = Eigen::Vector2d::Zero();
  double lo = 0, hi = 0;  // enclosure of V̇ (kind "vdot") or of V (kind "boundary")
  std::string kind;       // "vdot": V̇ < 0 not proved; "boundary": B reaches its grid's border
  std::string why;        // why it is not decided (or "a counterexample at its centre")
};

// B: the cells of a uniform grid that belong to it; cell (i, j) is [x1_min + i h1, x1_min +
// (i + 1) h1] × [x2_min + j h2, x2_min + (j + 1) h2] (shifted coordinates, rad and rad/s).
struct CellSet {
  double x1_min = 0, x2_min = 0, h1 = 0, h2 = 0;
  int n1 = 0, n2 = 0;
  std::vector<char> in;  // in[i * n2 + j] = 1: the cell belongs to B

  bool contains(double x1, double x2) const;  // half-open cells
  long count() const;
  std::array<double, 4> bounding_box() const;  // of B's cells: x1_min, x1_max, x2_min, x2_max
};

// The outcome of one proof at one level.
struct CertifyProof {
  double level = 0;
  bool certified = false;
  CellSet cells;  // B
  std::array<double, 4> box = {
      0, 0, 0, 0};         // B's bounding box: x1_min, x1_max (rad), x2_min, x2_max (rad/s)
  bool box_found = false;  // a B with V > c next to it was found
  long boxes = 0;          // boxes examined (boundary segments included)
  long proved = 0, discarded = 0, local = 0;  // leaves: V̇ < 0, V > c, inside N
  int depth = 0;                              // deepest split
  long failing_count = 0;
  std::vector<CertifyBox> failing;                      // the first max_failing failing boxes
  std::vector<CertifyLeaf> leaves;                      // with CertifyOptions::record_leaves
  std::optional<CertifyCounterexample> counterexample;  // the first one found
  std::string message;  // "not decided: ..." or "refuted: ..." when not certified

  CertifyDecision decision() const;
};

// The local certificate (c): W = xᵀPx, E = {W ≤ w0}, N = [−n1, n1] × [−n2, n2] ⊂ E.
struct LocalCertificate {
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
  double w0 = 0;
  double n1 = 0, n2 = 0;  // rad, rad/s
  double rho = 0;         // Ẇ < 0 for 0 < |x| < rho (Euclidean, shifted coordinates)
};

struct CertifyResult {
  double level = 0;  // the level asked for (options.level or (1 − kDefaultBackoff)·c_verified)
  double c_verified = 0;                                    // the sampled (ray) critical level
  bool certified = false;                                   // the proof at `level` holds
  CertifyDecision decision = CertifyDecision::kNotDecided;  // at `level`
  std::optional<double> c_certified;  // the largest certified level found; empty: none
  // The lowest level tried with a counterexample (CertifyCounterexample): no proof holds at or
  // above it. Empty when none was exhibited.
  std::optional<double> c_refuted;
  std::optional<CertifyCounterexample> counterexample;  // at c_refuted
  // The lowest level tried that failed without a counterexample (the bracket top when it is
  // below c_refuted): V̇ < 0 neither proved nor refuted there; not_decided says where and why.
  std::optional<double> c_not_decided;
  std::string not_decided;  // the proof's message at c_not_decided
  CertifyProof proof;       // at `level`
  CertifyProof best;        // at c_certified (== proof when that is `level`)
  LocalCertificate local;
  double pm_defect = 0;            // rad/s², |P_m − P_e sin(δ_s − θ1)| bound
  int proofs = 0;                  // levels tried
  std::optional<EcctResult> ecct;  // at c_certified
  double seconds = 0;
  std::string message;
};

// The certificate as one JSON object (text): level, c_verified (and c_sampled, its name by
// SPEC §7's words: the ray level), certified, decision, c_certified, c_refuted (with
// counterexample), c_not_decided (with not_decided), box, cells, grid, boxes, depth, proved,
// discarded, local, failing_count, failing, proof_message, local_certificate, pm_defect,
// arithmetic, proofs, ecct, cct, error, conservative, ecct_message, message, seconds; what
// `lyapkit certify --json` prints (with the candidate).
std::string to_json(const CertifyResult& r);

// Proves R for V (degree ≥ 2, shifted coordinates of model's post-fault SEP) at options.level
// or c_verified, then (options.search) bisects to the largest certified level within
// options.tolerance, downward if the level fails and upward if it holds. Throws Error for bad
// options, a level or c_verified that is not a finite number > 0, a V without a positive
// definite quadratic part, or a local certificate that cannot be built; Cancelled once
// options.should_stop says so.
CertifyResult certify(const GflModel& model, const Polynomial2& V, double c_verified,
                      const CertifyOptions& options = {});

// The proof at one level (no search).
CertifyProof certify_level(const GflModel& model, const Polynomial2& V, double level,
                           const CertifyOptions& options = {});

}  // namespace lyapkit
