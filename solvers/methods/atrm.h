// ATRM (paper §IV.D, SPEC §4 "ATRM", SPEC §8): grow an estimate {V0 ≤ k0} of the stability
// domain by trajectory reversing, V(x, t) = V0(Φ_t(x)) truncated at degree N (symbolic/atrm.h,
// closed form), with the time t_s at which the truncated V_t stops passing its level check on
// {V_t ≤ k0} (a check on rays: *sampled*, not proved), over a list of degrees (eq. (17)). The
// result is the sampled expansion with the largest eCCT; the interval prover
// (solvers/certify/) then decides its region {V ≤ k0}: *certified* is the prover's word only.
// ATRM runs on a fault scenario's post-fault SEP, with the Taylor data of its right-hand side. A
// post-fault stage with a swing form (System::swing_form: the built-in GFL converter's) runs the
// 2-state kernel of solvers/methods/atrm_2d_internal.h: rays in its box, the paper's level-curve
// reading of t_s for a start that is not a Lyapunov function, the adaptive level, areas, its real
// CCT. Any other (a model file's) runs in directions of V0's metric, with the coverage of its
// simulated reference domain.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/poly/polynomial.h"
#include "lib/system.h"
#include "solvers/certify/certify.h"
#include "solvers/domain/reference_domain.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"

namespace lyapkit {

// The t_s search of one expansion (paper §IV.D): steps t_first·growth^k while V_t passes its
// level check, then bisection of the first failure to t_tol. All in s of reversed time.
struct AtrmTimeSearch {
  double t_first = 0.02, growth = 1.6, t_max = 5.0, t_tol = 2e-4;
  // Throws Error("WHERE: FIELD must be ...") unless t_max is in (0, 100] s, t_first in
  // [1e-6 s, t_max), growth in [1.01, 100] and t_tol in [1e-9 s, t_max] (bounds that keep the
  // search finite: at most log(t_max/t_first)/log(growth) steps and log2(t_max/t_tol) halvings).
  void validate(const char* where) const;
};

struct AtrmOptions : AtrmTimeSearch {
  // Start V0: the n(n+1)/2 coefficients of x_i x_j (i ≤ j) in graded order (2 states: a, b, c of
  // a x1² + b x1x2 + c x2²; the paper's {1, 0, 0.01} with k0 = 0.8), with k0. None: the sound
  // start V0 = xᵀPx, AᵀP + PA = −Q, k0 = margin · (its critical level).
  std::optional<std::vector<double>> v0;
  // Q of a model file's sound start, graded coefficients as v0; empty: default_phi(n)
  // (x1² + 0.05 (x2² + … + xn²); Q = I shrinks the start region of the 3-state LPF model to a thin
  // ellipsoid, eCCT about 4x shorter). The built-in's sound start has Q = I and takes none.
  std::vector<double> start_q;
  std::optional<double> k0;      // required with v0; refused at or above the sound start's level
  std::optional<double> margin;  // sound start without k0 only; empty: kDefaultMargin
  static constexpr double kDefaultMargin = 0.9;
  // One expansion each, non-decreasing, 2..30; empty: the model's (below). The dimension of p
  // grows like N^n/n!.
  std::vector<int> degrees;
  // The built-in's: {6, .., 22} gives 4.3-4.6 % error in under a second; {6, 10, .., 30} about
  // 3.1 % in about 1.5 s.
  static inline const std::vector<int> kBuiltinDegrees = {6, 10, 14, 18, 22};
  // A model file's: for 3 states 282 coefficients at the last expansion.
  static inline const std::vector<int> kModelDegrees = {4, 6, 8, 10};
  // The level checks in the model's geometry, which the run sets: kBox for a swing form
  // (System::swing_form, the built-in GFL's stages: rays in its box), else kMetric (directions in
  // V0's metric). search_level: inside the t_s search; final_level: the full check of the last
  // expansion's final V, empty: the defaults of that geometry (CriticalLevelOptions{} or
  // metric_rays()).
  CriticalLevelOptions search_level = cheap_level_options();
  std::optional<CriticalLevelOptions> final_level;
  bool adaptive = true;      // the built-in: also the adaptive-level variant (extra level checks)
  bool estimate_cct = true;  // eCCT of each expansion (a model file: with a [fault] stage)
  // Prove the reported expansion's region {V ≤ k0} with the interval prover (level k0, no level
  // search; SPEC §7's `certified`; a model file: n ≤ kMaxCertifyStates, kAtrmProofBoxes boxes).
  // false: AtrmResult::certified stays false.
  bool certify = true;
  EcctOptions ecct;
  DomainSampleOptions reference;  // a model file: the simulated reference domain of the coverage

  static CriticalLevelOptions cheap_level_options();
  // The degrees of a run on `scenario`: degrees, or the model's default when empty.
  const std::vector<int>& degrees_for(const FaultScenario& scenario) const;

  // Throws Error("WHERE: FIELD ...") for degrees not non-decreasing in 2..30, a v0 without k0,
  // k0 not a finite number > 0, margin outside (0, 1) or given with k0, a bad t_s search
  // (AtrmTimeSearch), level options bad in either geometry, or bad ecct. atrm also refuses a v0
  // or start_q not of n(n+1)/2 finite numbers forming a positive definite form, and a start_q for
  // the built-in.
  void validate(const char* where) const;
};

// The box budget of a model file's proof: a 2-state region is decided well within it (smib:
// about 5 000 boxes, 0.2 s); the 3-state LPF model's degree-10 region is not decided after it
// (6 s).
inline constexpr long kAtrmProofBoxes = 100000;

// One expansion (eq. (16) at degree N, then t_s).
struct AtrmExpansion {
  int degree = 0;
  double t_s = 0;             // first t at which the check of V_t fails (bracket top), s
  double t_used = 0;          // t_s − ε: the last t that passed (bracket bottom), s
  bool t_s_found = false;     // false: V_t passed at every step up to t_max (t_s = t_used =
                              // the last step tried)
  bool fell_back = false;     // V_{t_used} ended worse than the start: t_used reset to 0
  Polynomial V;               // V(·, p(t_used)), degree N, shifted coordinates
  struct LevelCheck {         // critical level of V (final options for the last expansion,
    std::optional<double> c;  // search options for earlier ones), found on rays
    bool verified = false;    // and verified by the ray check
  } check;
  double level = 0;             // k0
  std::optional<double> area;   // the built-in: of {V < k0}, rad²/s
  std::optional<double> ecct;   // s
  std::optional<double> error;  // the built-in: (cct − ecct)/cct
  // The level check passed: V's critical level, found on rays, is verified by the ray check and
  // c ≥ k0. Sampled, not proved (the interval prover decides the reported expansion only:
  // AtrmResult::certified).
  bool sampled = false;
  std::string reason;  // why V fails the sampled check ("level check failed: ..."); "" if it passes
  std::string t_s_reason;  // what failed at t_s (or "passed up to t_max")
  // max|p(0) − p0| / max|p0| of the closed form: its cancellation error (large when A is close
  // to a repeated eigenvalue). V at t = 0 is the start itself, not the closed form's value.
  double closed_form_residual = 0;
  // The built-in's adaptive variant: over the t visited, the region {V_t < c*(t)} of largest
  // area.
  double adaptive_t = 0, adaptive_level = 0;
  std::optional<double> adaptive_area, adaptive_ecct;
  bool adaptive_sampled = false;  // {V_t < c*(t)} passed the (sampled) level check
  int level_evaluations = 0;      // critical_level calls of the t_s search
  double seconds = 0;
};

struct AtrmResult {
  Polynomial V0;
  double k0 = 0;
  std::optional<double> start_level;  // critical level of V0 whose sampled ray check passed
  bool sound_start = false;  // V0's sampled level check passed and k0 is below it (the default)
  std::vector<AtrmExpansion> expansions;
  // The result: the sampled expansion with the largest eCCT (the largest area without eCCTs; on
  // a tie the lower degree). Empty when no expansion passes the sampled check. An expansion that
  // did not grow holds the previous one's V and is not counted twice.
  std::optional<size_t> best;
  bool sampled = false;  // some expansion passes the sampled check (the reported one)
  // The interval prover's decision on the reported expansion's {V ≤ k0} (options.certify; a
  // model file: n ≤ kMaxCertifyStates).
  std::optional<CertifyResult> certificate;
  bool certified = false;  // certificate->certified: the region {V ≤ k0} is proved
  // certified, and its ecct and the real cct both known with ecct ≤ cct.
  bool conservative = false;
  // The reported region's eCCT against the real CCT (the built-in: the expansion's eCCT, empty
  // without options.estimate_cct; a model file: with a [fault] stage and a sampled expansion,
  // from the certified region when certified).
  std::optional<EcctResult> ecct;
  // A model file: the share of the simulated reference domain its region {V ≤ k0} (the
  // star-shaped part about the SEP) covers.
  Coverage coverage;
  DomainSample reference;
  std::string message;

  // The reported expansion: expansions[*best], or the last one when none passes.
  const AtrmExpansion& reported() const;
};

// Validates the options, then throws Error for a start form of the wrong size or not positive
// definite, a sound start whose level cannot be verified or with k0 at or above it, a start
// region {V0 ≤ k0} beyond the level search's box or radius or below its resolution, the closed
// form's errors (A not Hurwitz, an L_m with a repeated eigenvalue), and for a result that is not
// finite (naming the quantity: inputs whose scale overflows double), and for a post-fault stage
// without Taylor data (neither the built-in's nor a model file's).
AtrmResult atrm(const FaultScenario& scenario, const AtrmOptions& options = {});

}  // namespace lyapkit
