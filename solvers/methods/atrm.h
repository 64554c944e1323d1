// ATRM (paper §IV.D, SPEC §4 "ATRM"): grow an estimate {V0 ≤ k0} of the stability domain by
// trajectory reversing, V(x, t) = V0(Φ_t(x)) truncated at degree N (symbolic/atrm.h), with
// the time t_s at which the truncated V_t stops passing its level check on {V_t ≤ k0} (a check on
// rays: *sampled*, not proved), and the expansions of eq. (17) over a list of degrees. The
// result is the sampled expansion with the largest eCCT; the interval prover
// (solvers/certify/certify.h) then decides its region {V ≤ k0}: *certified* is the prover's word
// only.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "lib/poly/polynomial.h"
#include "solvers/certify/certify.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/atrm_time_search.h"

namespace lyapkit {

struct AtrmOptions : AtrmTimeSearch {
  // Start V0 = a x1² + b x1x2 + c x2² with level k0 (the paper: {1, 0, 0.01}, 0.8). Empty: the
  // sound default V0 = xᵀPx, AᵀP + PA = −I, k0 = margin · (critical level of V0).
  std::optional<std::array<double, 3>> v0;
  std::optional<double> k0;      // required with v0; refused at or above the start's level
  std::optional<double> margin;  // sound start without k0 only; empty: kDefaultMargin
  static constexpr double kDefaultMargin = 0.9;
  // One expansion each, non-decreasing, 2..30. {6, .., 22}: 4.3-4.6 % error in under a second;
  // {6, 10, .., 30} reaches about 3.1 % in about 1.5 s.
  std::vector<int> degrees = {6, 10, 14, 18, 22};
  CriticalLevelOptions search_level = cheap_level_options();  // used inside the t_s search
  CriticalLevelOptions final_level;  // the full check of the last expansion's final V
  bool adaptive = true;              // also report the adaptive-level variant (extra level checks)
  bool estimate_cct = true;
  // Prove the reported expansion's region {V ≤ k0} with the interval prover (certify at level
  // k0, no level search; SPEC §7's `certified`). false: AtrmResult::certified stays false.
  bool certify = true;
  EcctOptions ecct;

  static CriticalLevelOptions cheap_level_options();

  // Throws Error naming the field for a bad value: degrees not non-decreasing in 2..30, a v0
  // that is not finite or not a positive definite quadratic form (4ac − b² finite and > 0),
  // a v0 without k0, a k0 that is not a finite number > 0, margin outside (0, 1) or given with
  // k0, a t_s search out of its bounds (t_max in (0, 100] s, t_first in [1e-6 s, t_max),
  // growth in [1.01, 100], t_tol in [1e-9 s, t_max]), or bad search_level, final_level or ecct.
  void validate(const char* where) const;
};

// One expansion (eq. (16) at degree N, then t_s).
struct AtrmExpansion {
  int degree = 0;
  double t_s = 0;              // first t at which the check of V_t fails (bracket top), s
  double t_used = 0;           // t_s − ε: the last t that passed (bracket bottom), s
  bool t_s_found = false;      // false: V_t passed at every step up to t_max (t_s = t_used =
                               // the last step tried)
  bool fell_back = false;      // V_{t_used} ended worse than the start: t_used reset to 0
  Polynomial2 V;               // V(·, p(t_used)), degree N
  CriticalLevelResult check;   // critical level of V (final_level for the last expansion,
                               // search_level for earlier ones)
  double level = 0;            // k0
  std::optional<double> area;  // of {V < k0}, rad²/s
  std::optional<double> ecct, error;
  // The level check passed: V's critical level, found on rays, is verified by the ray check and
  // c ≥ k0. Sampled, not proved (the interval prover decides the reported expansion only:
  // AtrmResult::certified).
  bool sampled = false;
  std::string reason;  // why V fails the sampled check ("level check failed: ..."); "" if it passes
  std::string t_s_reason;  // what failed at t_s (or "passed up to t_max")
  // max|p(0) − p0| / max|p0| of the closed form: its cancellation error (large when A is close
  // to a repeated eigenvalue). V at t = 0 is the start itself, not the closed form's value.
  double closed_form_residual = 0;
  // Adaptive variant: over the t visited, the region {V_t < c*(t)} of largest area.
  double adaptive_t = 0, adaptive_level = 0;
  std::optional<double> adaptive_area, adaptive_ecct;
  bool adaptive_sampled = false;  // {V_t < c*(t)} passed the (sampled) level check
  int level_evaluations = 0;      // critical_level calls of the t_s search
  int closed_form_terms = 0;
  double seconds = 0;
};

struct AtrmResult {
  Polynomial2 V0;
  double k0 = 0;
  std::optional<double> start_level;  // critical level of V0 (search options)
  bool start_sampled = false;         // V0 passes the (sampled) level check at its own level
  bool sound_start = false;  // the default start (a strict Lyapunov function, k0 below its level)
  std::vector<AtrmExpansion> expansions;
  std::optional<double> cct;  // real CCT by simulation
  // The result: the sampled expansion with the largest eCCT (the largest area without eCCTs; on
  // a tie the lower degree). Empty when no expansion passes the sampled check.
  std::optional<size_t> best;
  bool sampled = false;  // some expansion passes the sampled check (the reported one)
  // The interval prover's decision on the reported expansion's {V ≤ k0} (options.certify).
  std::optional<CertifyResult> certificate;
  bool certified = false;  // certificate->certified: the region {V ≤ k0} is proved
  // certified, and its ecct and the real cct both known with ecct ≤ cct.
  bool conservative = false;
  // The reported expansion's eCCT against the real CCT (compare_with_real_cct: why one is
  // missing, up to which t_max); empty without options.estimate_cct.
  std::string ecct_message;
  std::string message;

  // The reported expansion: expansions[*best], or the last one when none passes.
  const AtrmExpansion& reported() const;
};

// Throws Error for bad options (AtrmOptions::validate), for k0 at or above the start
// function's critical level for the sound start ("k0 must be below ..."), for a start region
// {V0 ≤ k0} beyond the level search's box (search_level.delta_max, omega_max) or below its
// resolution (r_min of the box), and for a result
// that is not finite (naming the quantity: inputs whose scale overflows double).
AtrmResult atrm(const GflModel& model, const AtrmOptions& options = {});

// Where V0̇ = ∇V0·f ≥ 0 on the level curve {V0 = k0} (the paper's start is not a Lyapunov
// function there): arcs of θ, x(θ) = r(θ)(cos θ, σ sin θ) on the curve, σ = √(a/c), found on
// `samples` angles and with their ends bisected on the sign of V̇0, each with its end points
// and the point of largest V̇0. Throws Error unless V0 is quadratic positive definite and
// k0 a finite number > 0.
struct PositiveArc {
  double theta_begin, theta_end;  // rad, increasing (an arc through θ = 0 may begin below 0)
  Eigen::Vector2d begin, end;     // x(θ_begin), x(θ_end), shifted coordinates
  Eigen::Vector2d worst;          // shifted coordinates
  double max_vdot;
};
std::vector<PositiveArc> positive_vdot_arcs(const Polynomial2& V0, double k0, const VectorField& f,
                                            int samples = 3600);

}  // namespace lyapkit
