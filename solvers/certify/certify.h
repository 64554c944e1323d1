// Certified regions (issue 11, SPEC §7/§8): a proof in outward-rounded ball arithmetic (Arb) that
// every state of R = {x ∈ B : V(x) ≤ c} settles on the post-fault SEP, for a polynomial V in
// x = state − SEP and the TRUE post-fault dynamics (not the Taylor truncation):
//  (a) B, a union of cells of a uniform grid reached from the SEP's cell through cells not
//      proved V > c; the cells next to B are proved V > c, so V > c on ∂B and R is forward
//      invariant while V decreases;
//  (b) V̇ < 0 on R outside a small box N around the SEP, by branch-and-bound (boxes discarded
//      when V > c, proved when V̇ < 0, else split down to max_depth);
//  (c) N lies in E = {W ≤ w0}, W = xᵀPx from the linearisation, on which Ẇ < 0 (the Taylor
//      remainder bounded in balls): trajectories that reach N stay in E and converge.
// The dynamics certified are f(x) = F(SEP + x) − F(SEP) (the SEP exactly the origin);
// `pm_defect` bounds |F(SEP)|, the constant change this makes (the built-in GFL's P_m change).
//
// The ball enclosure of F is the post-fault System's capability, and it chooses the prover:
// a swing form (System::swing_form: the built-in GFL's stages, n = 2) gets the 2-D certificate
// trees with the analytic ball field (rigorous sin/cos of paper eq. (3)); compiled tapes
// (System::tape_form: a model file's stage, n ≤ kMaxCertifyStates) get the n-state prover.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lib/poly/polynomial.h"
#include "lib/system.h"
#include "solvers/certify/certify_options.h"
#include "solvers/flow/ecct.h"

namespace lyapkit {

inline constexpr int kMaxCertifyStates = 3;

// A box of the proof: x_d ∈ centre[d] ± width[d]/2 (shifted coordinates, the states' units).
struct CertifyBox {
  std::vector<double> centre, width;
  double lo = 0, hi = 0;  // enclosure of V̇ (kind "vdot") or of V (kind "boundary")
  std::string kind;       // "vdot": V̇ < 0 not proved; "boundary": B reaches its grid's border
  std::string why;        // why it is not decided (or "a counterexample at its centre")
};

// B: cells of a uniform grid; cell (i_1, .., i_n) is ∏ [min_d + i_d h_d, min_d + (i_d + 1) h_d].
struct CellGrid {
  std::vector<double> min, h;
  std::vector<int> n;
  std::vector<char> in;  // in[Σ i_d · stride_d] = 1 (row-major, the last index fastest)

  bool contains(const double* x) const;  // half-open cells
  long count() const;
  // B's bounding box: [lo, hi] per state.
  std::vector<std::array<double, 2>> bounding_box() const;
};

// The outcome of one proof at one level.
struct CertifyProof {
  double level = 0;
  bool certified = false;
  CellGrid cells;                             // B
  std::vector<std::array<double, 2>> box;     // B's bounding box per state
  long boxes = 0;                             // boxes examined (boundary segments included)
  long proved = 0, discarded = 0, local = 0;  // leaves: V̇ < 0, V > c, inside N
  int depth = 0;                              // deepest split
  long failing_count = 0;
  std::vector<CertifyBox> failing;                      // the first max_failing
  std::vector<CertifyLeaf> leaves;                      // with CertifyOptions::record_leaves
  std::optional<CertifyCounterexample> counterexample;  // the first one found
  std::string message;  // "not decided: ..." or "refuted: ..." when not certified

  CertifyDecision decision() const;
};

// (c): W = xᵀPx, E = {W ≤ w0}, N = ∏[−n_d, n_d] ⊂ E; Ẇ < 0 for 0 < |x| < rho (the 2-D prover:
// Euclidean in x; the n-state prover: in z = D⁻¹x, D_d = 1/sqrt(Q_dd), Q V's quadratic part).
struct LocalCertificate {
  Eigen::MatrixXd P;  // in x (n-state prover: D⁻¹P_zD⁻¹, rounded; the proof holds for P_z)
  double w0 = 0;
  std::vector<double> n;
  double rho = 0;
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
  double pm_defect = 0;  // |F(SEP)| bound (the built-in GFL: |P_m − P_e sin α|), state units/s
  int proofs = 0;        // levels tried
  std::optional<EcctResult> ecct;  // at c_certified, for a scenario with a fault stage
  double seconds = 0;
  std::string message;
};

// The certificate as one JSON object (text), what `lyapkit certify --json` prints (with the
// candidate): level, c_verified (and c_sampled, its name by SPEC §7's words: the ray level),
// certified, decision, c_certified, c_refuted (with counterexample), c_not_decided (with
// not_decided), box ({"x1": [lo, hi], ..}), cells, grid ({"x1_min", .., "h", "n"}), boxes,
// depth, proved, discarded, local, failing_count, failing, proof_message, local_certificate,
// pm_defect, arithmetic, proofs, ecct, cct, error, conservative, ecct_message, message, seconds.
std::string to_json(const CertifyResult& r);

// Proves R for V (degree ≥ 2, coordinates x = state − scenario's post-fault SEP) at options.level
// or (1 − kDefaultBackoff)·c_verified, then (options.search) bisects to the largest certified
// level within options.tolerance, downward if the level fails and upward if it holds; the eCCT
// at c_certified (options.estimate_cct, a scenario with a fault stage). Throws
// Error("certify: ...") for bad options, a level or c_verified that is not a finite number > 0,
// a V of another dimension or without a positive definite quadratic part, a post-fault stage
// without a ball enclosure or of more than kMaxCertifyStates states, or a local certificate that
// cannot be built; Cancelled once options.should_stop says so.
CertifyResult certify(const FaultScenario& scenario, const Polynomial& V, double c_verified,
                      const CertifyOptions& options = {});

// r's region {x ∈ B : V ≤ c_certified} (r.best's B) as the region of an eCCT: y = x − SEP, each
// state of the post-fault stage with a period wrapped (shifted_state), in a cell of B and
// V(y) ≤ c_certified — the decision of NAME_is_inside of the header with r's region
// (evaluator_is_inside_certified). Throws Error("ecct: ...") when r has no certified level or
// its grid or V is not of the scenario's dimension.
EcctRegion certified_ecct_region(const FaultScenario& scenario, const Polynomial& V,
                                 const CertifyResult& r);

// The Zubov degree M certified when none is given: the paper's 16 up to 2 states, 6 for 3.
// models/gfl_pll_lpf.toml (README "Model files"): V^(6) certifies at 0.99·c_verified; at M = 10
// {x ∈ B : V ≤ c} reaches a far dip of V (δ − δ_s ≈ −4 rad) where V̇ < 0 is not proved, and at
// M = 16 B's flood leaks into far regions where V < 0.
int default_certify_degree(int states);

// Throws Error("certify: model NAME has N states; ...") for more than kMaxCertifyStates states.
void require_certify_states(int states, const std::string& model);

}  // namespace lyapkit
