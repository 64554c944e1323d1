// ATRM (paper §IV.D, SPEC §4 "ATRM"): grow an estimate {V0 ≤ k0} of the stability domain by
// trajectory reversing, V(x, t) = V0(Φ_t(x)) truncated at degree N (symbolic/atrm.h), with
// the time t_s at which the truncated V_t stops being certified on {V_t ≤ k0}, and the
// expansions of eq. (17) over a list of degrees.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lib/model.h"
#include "lib/polynomial.h"
#include "solvers/critical_level.h"
#include "solvers/ecct.h"

namespace lyapkit {

struct AtrmOptions {
  // Start V0 = a x1² + b x1x2 + c x2² with level k0 (the paper: {1, 0, 0.01}, 0.8). Empty: the
  // sound default V0 = xᵀPx, AᵀP + PA = −I, k0 = margin · (critical level of V0).
  std::optional<std::array<double, 3>> v0;
  std::optional<double> k0;  // required with v0; refused at or above the start's level
  double margin = 0.9;
  // One expansion each, non-decreasing, 2..30. {6, .., 22}: 4.3-4.6 % error in under a second;
  // {6, 10, .., 30} reaches about 3.1 % in about 1.5 s.
  std::vector<int> degrees = {6, 10, 14, 18, 22};
  // t_s search: steps t_first·growth^k until the level check fails, then bisection to t_tol.
  double t_first = 0.02, growth = 1.6, t_max = 5.0, t_tol = 2e-4;  // s (of reversed time)
  CriticalLevelOptions search_level = cheap_level_options();       // used inside the t_s search
  CriticalLevelOptions final_level;  // the full check of the last expansion's final V
  bool adaptive = true;              // also report the adaptive-level variant (extra level checks)
  bool estimate_cct = true;
  EcctOptions ecct;

  static CriticalLevelOptions cheap_level_options();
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
  bool certified = false;     // check verified and c ≥ k0
  bool conservative = false;  // certified and ecct ≤ cct
  // Adaptive variant: over the t visited, the region {V_t < c*(t)} of largest area.
  double adaptive_t = 0, adaptive_level = 0;
  std::optional<double> adaptive_area, adaptive_ecct;
  bool adaptive_certified = false;
  int level_evaluations = 0;  // critical_level calls of the t_s search
  int closed_form_terms = 0;
  double seconds = 0;
};

struct AtrmResult {
  Polynomial2 V0;
  double k0 = 0;
  std::optional<double> start_level;  // critical level of V0 (search options)
  bool start_verified = false;        // V0 passes the level check at its own level
  bool sound_start = false;  // the default start (a strict Lyapunov function, k0 below its level)
  std::vector<AtrmExpansion> expansions;
  std::optional<double> cct;  // real CCT by simulation
  bool certified = false;     // the final expansion's region passes the level check
  bool conservative = false;  // certified and its ecct ≤ cct
  std::string message;
};

// Throws Error for bad options: degrees not increasing or outside 2..30, a v0 that is not a
// positive definite quadratic form, a missing k0 with v0, k0 ≤ 0, or k0 at or above the start
// function's critical level for the sound start ("k0 must be below ...").
AtrmResult atrm(const GflModel& model, const AtrmOptions& options = {});

// Where V0̇ = ∇V0·f ≥ 0 on the level curve {V0 = k0} (the paper's start is not a Lyapunov
// function there): angle arcs θ of x = (√(k0/a') cos θ, ...) sampled on `samples` points,
// returned as [θ_begin, θ_end] pairs with the point of largest V̇0 on each.
struct PositiveArc {
  double theta_begin, theta_end;
  Eigen::Vector2d worst;  // shifted coordinates
  double max_vdot;
};
std::vector<PositiveArc> positive_vdot_arcs(const Polynomial2& V0, double k0, const VectorField& f,
                                            int samples = 3600);

}  // namespace lyapkit
