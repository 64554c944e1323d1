// The Lyapunov trigger of the PLL-reset control (paper Fig. 6, SPEC §5): the Zubov V^(M) of
// the post-fault (post-LVRT) stage with its critical level c, built through the same library
// calls as `lyapkit zubov` (taylor_gfl → zubov → critical_level), so both agree exactly.
#pragma once

#include <array>
#include <string>

#include "lib/model.h"
#include "lib/polynomial.h"
#include "solvers/critical_level.h"

namespace lyapkit {

struct ResetTriggerOptions {
  int degree = 16;                             // Zubov M, as `lyapkit zubov --degree`
  std::array<double, 3> q = {1.0, 0.0, 0.05};  // φ = q0 x1² + q1 x1x2 + q2 x2²
  CriticalLevelOptions level;                  // rays = 720 as `lyapkit zubov --rays`
};

// V and its level; value() takes absolute PLL coordinates (δ rad, ω rad/s) and wraps
// δ − δ_s to (−π, π], as the generated evaluator does by default (SPEC §7).
struct ResetTrigger {
  Polynomial2 V;
  double c = 0;
  double sep_delta = 0;  // δ_s of the post-fault stage, rad
  bool level_verified = false;
  std::string level_message;

  double value(double delta, double omega) const;
  // Inside the estimated stability domain: the state lies in the origin's star-shaped part of
  // {V ≤ c}, i.e. V ≤ c on the whole segment from the SEP to it (kRaySamples points). Equal
  // to V ≤ c near the SEP; it also rejects the far-away valleys where the truncated
  // polynomial dips below c (even below 0) outside its domain.
  bool inside(double delta, double omega) const;
  // Not inside: the state is judged unstable and a reset fires (Fig. 6).
  bool fires(double delta, double omega) const { return !inside(delta, omega); }
  static constexpr int kRaySamples = 512;
};

// δ wrapped to (−π, π].
double wrap_angle(double delta);

// The trigger from a V already built (e.g. by the CLI's shared Zubov pipeline) and its level
// result. Throws Error if the level result has no finite c.
ResetTrigger make_reset_trigger(const Polynomial2& V, const CriticalLevelResult& level,
                                double sep_delta);

// Builds V^(M) for the post-fault stage of `model` (exact arithmetic, form V, as the zubov
// command's defaults) and its critical level. Throws Error if the options are invalid or no
// finite critical level exists (then there is no usable trigger).
ResetTrigger make_zubov_trigger(const GflModel& model, const ResetTriggerOptions& options = {});

}  // namespace lyapkit
