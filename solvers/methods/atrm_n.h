// ATRM for the post-fault SEP of a model file (paper §IV.D, SPEC §4 "ATRM", SPEC §8), the
// n-state counterpart of solvers/methods/atrm.h: from {V0 ≤ k0}, the expansions V_t = V0∘Φ_t
// truncated at each degree N (symbolic/atrm.h, closed form), t_s of each by the n-state level
// check (critical_level_n on rays: sampled, not proved), the best sampled expansion, and what it is
// worth (assess_atrm: the interval prover's decision on its region for n ≤ kMaxCertifyStates,
// eCCT against the real CCT, coverage of the simulated reference domain).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/poly/polynomial_n.h"
#include "solvers/certify/certify_n.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level_n.h"
#include "solvers/methods/atrm_time_search.h"
#include "solvers/methods/zubov_lyapunov_n.h"
#include "symbolic/model/model_file.h"

namespace lyapkit {

struct AtrmNOptions : AtrmTimeSearch {
  // Start V0: the n(n+1)/2 coefficients of x_i x_j (i ≤ j) in graded order (x1², x1x2, …), with
  // k0. Empty: the sound start V0 = xᵀPx, AᵀP + PA = −Q, Q the quadratic form of start_q,
  // k0 = margin · (its critical level).
  std::vector<double> v0;
  // Q of the sound start, graded coefficients as v0; empty: default_phi(n) (x1² + 0.05 (x2² + …
  // + xn²), scaled to the states as Zubov's default φ; Q = I shrinks the start region of the
  // 3-state LPF model to a thin ellipsoid, eCCT about 4x shorter).
  std::vector<double> start_q;
  std::optional<double> k0;      // required with v0; refused at or above the sound start's level
  std::optional<double> margin;  // sound start without k0 only; empty: AtrmOptions::kDefaultMargin
  // One expansion each, non-decreasing, 2..30. The dimension of p grows like N^n/n!: for 3
  // states {4, 6, 8, 10} is 282 coefficients at the last expansion.
  std::vector<int> degrees = {4, 6, 8, 10};
  CriticalLevelNOptions search_level = cheap_level_options();  // inside the t_s search
  CriticalLevelNOptions final_level;  // the full check of the last expansion's final V
  bool estimate_cct = true;           // eCCT of each expansion (with a [fault] stage)
  EcctOptions ecct;

  static CriticalLevelNOptions cheap_level_options();

  // Throws Error("WHERE: FIELD ...") for degrees not non-decreasing in 2..30, a v0 without k0,
  // k0 not a finite number > 0, margin outside (0, 1) or given with k0, a bad t_s search
  // (AtrmTimeSearch), or bad search_level, final_level or ecct. atrm_n also refuses a v0 or
  // start_q not of n(n+1)/2 finite numbers forming a positive definite form.
  void validate(const char* where) const;
};

// One expansion (eq. (16) at degree N, then t_s).
struct AtrmExpansionN {
  int degree = 0;
  double t_s = 0, t_used = 0;       // s: bracket top (first failing t) and bottom (last passing t)
  bool t_s_found = false;           // false: V_t passed every step up to t_max (t_s = t_used)
  bool fell_back = false;           // V_{t_used} ended worse than its start: t_used reset to 0
  PolynomialN V;                    // V(·, p(t_used)), degree N, shifted coordinates
  CriticalLevelNResult check;       // its level check (final_level for the last expansion)
  bool sampled = false;             // the level check on rays passed: c ≥ k0 (not proved)
  std::string reason;               // why V fails the sampled check; "" if it passes
  std::string t_s_reason;           // what failed at t_s (or "passed up to t_max")
  std::optional<double> ecct;       // s, first fault duration leaving {V ≤ k0} (with a [fault])
  double closed_form_residual = 0;  // max|p(0) − p0| / max|p0| of the closed form
  int closed_form_terms = 0, level_evaluations = 0;
  double seconds = 0;
};

struct AtrmNResult {
  PolynomialN V0;
  double k0 = 0;
  std::optional<double> start_level;  // verified critical level of V0 (final_level), if any
  bool sound_start = false;  // V0's level verified and k0 below it (the default start always)
  std::vector<AtrmExpansionN> expansions;
  // The sampled expansion with the largest eCCT (with a [fault] stage and estimate_cct), else
  // the last sampled one; empty when none passes the sampled check. An expansion that did not grow
  // holds the previous one's V and is not counted twice.
  std::optional<size_t> best;
  bool sampled = false;  // some expansion passes the sampled check (the reported one)
  std::string message;
  // expansions[*best], or the last one when none passes.
  const AtrmExpansionN& reported() const;
};

// Validates the options, then throws Error for a sound start whose level cannot be verified or
// with k0 at or above it, a start region {V0 ≤ k0} beyond the level search's radius, and the
// closed form's errors (A not Hurwitz, an L_m with a repeated eigenvalue).
AtrmNResult atrm_n(const ModelFile& model, const AtrmNOptions& options = {});

// The box budget of assess_atrm's proof: a 2-state region is decided well within it (smib: about
// 5 000 boxes, 0.2 s); the 3-state LPF model's degree-10 region is not decided after it (6 s).
inline constexpr long kAtrmProofBoxes = 100000;

// What the reported expansion is worth: the interval prover's decision on its region {V ≤ k0}
// (certify_n at level k0, no search, kAtrmProofBoxes boxes; n ≤ kMaxCertifyStates, else not
// run), its eCCT against
// the real CCT (with a [fault] stage and a sampled expansion), the share of the simulated reference
// domain its region {V ≤ k0} (the star-shaped part about the SEP) covers, and the verdicts.
struct AtrmAssessmentN {
  std::optional<EcctResult> ecct;  // empty: no [fault] stage, or nothing sampled
  Coverage coverage;
  DomainSample reference;
  bool sampled = false;                       // the reported region passes the sampled check
  std::optional<CertifyResultN> certificate;  // empty: more than kMaxCertifyStates states
  bool certified = false;                     // certificate->certified: {V ≤ k0} is proved
  bool conservative = false;                  // certified and eCCT ≤ real CCT, both known
};

// Throws Error as sample_reference_domain and ecct (solvers/flow/ecct.h) for invalid options.
AtrmAssessmentN assess_atrm(const ModelFile& model, const AtrmNResult& result,
                            const ZubovAssessmentNOptions& options = {});

}  // namespace lyapkit
