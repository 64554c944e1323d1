// Certified regions for a model file (SPEC §8, issue 11): the proof of solvers/certify/certify.h
// for the post-fault stage of a model with n ≤ 3 states, with its TRUE dynamics (the model's
// compiled tapes evaluated in Arb balls, not the Taylor truncation). In x = state − SEP:
//  (a) B, a union of cells of a uniform grid reached from the SEP's cell through cells not
//      proved V > c; the cells next to B are proved V > c, so V > c on ∂B;
//  (b) V̇ < 0 on R = {x ∈ B : V ≤ c} outside N, by branch-and-bound (boxes discarded when
//      V > c, proved when V̇ < 0, else split down to max_depth);
//  (c) N = ∏[−n_d, n_d] ⊂ E = {W ≤ w0}, W = zᵀP_z z in z = D⁻¹x (D_d = 1/sqrt(Q_dd), Q V's
//      quadratic part), A_zᵀP_z + P_zA_z = −I, on which Ẇ < 0 (the Taylor remainder bounded by
//      the second derivatives of f over a box around the SEP).
// The dynamics certified are f(x) = F(SEP + x) − F(SEP) (the SEP exactly the origin);
// `pm_defect` bounds |F(SEP)|, the constant change this makes (the built-in GFL's P_m change).
// The n-state types also carry the 2-state certificate (as_n) for one JSON writer and printer.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lib/poly/polynomial_n.h"
#include "solvers/certify/certify_options.h"
#include "solvers/flow/ecct.h"
#include "symbolic/model/model_file.h"

namespace lyapkit {

inline constexpr int kMaxCertifyStates = 3;

// A box of the proof: x_d ∈ centre[d] ± width[d]/2 (shifted coordinates, the states' units).
struct CertifyBoxN {
  std::vector<double> centre, width;
  double lo = 0, hi = 0;  // enclosure of V̇ (kind "vdot") or of V (kind "boundary")
  std::string kind;       // "vdot": V̇ < 0 not proved; "boundary": B reaches its grid's border
  std::string why;        // why it is not decided (or "a counterexample at its centre")
};

// A leaf of a proof, for an independent replay: x_d ∈ mid[d] ± rad[d].
struct CertifyLeafN {
  CertifyLeaf::Kind kind;
  std::vector<double> mid, rad;
};

// B: cells of a uniform grid; cell (i_1, .., i_n) is ∏ [min_d + i_d h_d, min_d + (i_d + 1) h_d].
struct CellGridN {
  std::vector<double> min, h;
  std::vector<int> n;
  std::vector<char> in;  // in[Σ i_d · stride_d] = 1 (row-major, the last index fastest)

  bool contains(const double* x) const;  // half-open cells
  long count() const;
  // B's bounding box: [lo, hi] per state.
  std::vector<std::array<double, 2>> bounding_box() const;
};

struct CertifyProofN {
  double level = 0;
  bool certified = false;
  CellGridN cells;                         // B
  std::vector<std::array<double, 2>> box;  // B's bounding box per state
  bool box_found = false;
  long boxes = 0;
  long proved = 0, discarded = 0, local = 0;
  int depth = 0;
  long failing_count = 0;
  std::vector<CertifyBoxN> failing;                     // the first max_failing
  std::vector<CertifyLeafN> leaves;                     // with CertifyOptions::record_leaves
  std::optional<CertifyCounterexample> counterexample;  // the first one found
  std::string message;  // "not decided: ..." or "refuted: ..." when not certified

  CertifyDecision decision() const;
};

// (c): W = xᵀPx, E = {W ≤ w0}, N = ∏[−n_d, n_d] ⊂ E; Ẇ < 0 for 0 < |z| < rho (z = D⁻¹x).
struct LocalCertificateN {
  Eigen::MatrixXd P;  // in x (D⁻¹P_zD⁻¹, rounded; the proof holds for P_z)
  double w0 = 0;
  std::vector<double> n;
  double rho = 0;
};

struct CertifyResultN {
  double level = 0;
  double c_verified = 0;
  bool certified = false;
  CertifyDecision decision = CertifyDecision::kNotDecided;
  std::optional<double> c_certified;
  std::optional<double> c_refuted;  // as CertifyResult's
  std::optional<CertifyCounterexample> counterexample;
  std::optional<double> c_not_decided;
  std::string not_decided;
  CertifyProofN proof;  // at `level`
  CertifyProofN best;   // at c_certified
  LocalCertificateN local;
  double pm_defect = 0;  // |F(SEP)| bound (the built-in GFL: |P_m − P_e sin α|), state units/s
  int proofs = 0;
  std::optional<EcctResult> ecct;  // at c_certified, for a model with a [fault] stage
  double seconds = 0;
  std::string message;
};

struct CertifyResult;  // solvers/certify/certify.h

// The 2-state certificate in the n-state types (leaves left out).
CertifyResultN as_n(const CertifyResult& r);

// The certificate as one JSON object, the fields of to_json(CertifyResult) with n numbers per
// box, centre and width ("box": {"x1": [lo, hi], ..}; "grid": {"x1_min", .., "h", "n"}).
std::string to_json(const CertifyResultN& r);

// certify() for V (degree ≥ 2, coordinates x = state − post-fault SEP) of a model file: the
// proof at options.level or (1 − kDefaultBackoff)·c_verified, then (options.search) the level
// search of certify(). Throws Error("certify: ...") for bad options, a level or c_verified that
// is not a finite number > 0, a V of another dimension or without a positive definite
// quadratic part, more than kMaxCertifyStates states, or a local certificate that cannot be
// built (the dynamics not finite near the SEP).
CertifyResultN certify(const ModelFile& model, const PolynomialN& V, double c_verified,
                       const CertifyOptions& options = {});

// r's region {x ∈ B : V ≤ c_certified} (r.best's B) as the region of an eCCT: y = x − SEP, each
// state of the post-fault stage with a period wrapped (shifted_state), in a cell of B and
// V(y) ≤ c_certified — the decision of NAME_is_inside of the header with r's region
// (evaluator_is_inside_certified). Throws Error("ecct: ...") when r has no certified level or
// its grid or V is not of the scenario's dimension.
EcctRegion certified_ecct_region(const FaultScenario& scenario, const PolynomialN& V,
                                 const CertifyResultN& r);

// The Zubov degree M certified when none is given: the paper's 16 up to 2 states, 6 for 3.
// models/gfl_pll_lpf.toml (README "Model files"): V^(6) certifies at 0.99·c_verified; at M = 10
// {x ∈ B : V ≤ c} reaches a far dip of V (δ − δ_s ≈ −4 rad) where V̇ < 0 is not proved, and at
// M = 16 B's flood leaks into far regions where V < 0.
int default_certify_degree(const ModelFile& model);

// Throws Error("certify: model NAME has N states; ...") for more than kMaxCertifyStates states.
void require_certify_states(const ModelFile& model);

// The proof at one level (no search).
CertifyProofN certify_level(const ModelFile& model, const PolynomialN& V, double level,
                            const CertifyOptions& options = {});

}  // namespace lyapkit
