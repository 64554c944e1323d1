// The 2-state kernel of ATRM (solvers/methods/atrm.h) for the built-in GFL converter, and the steps
// it shares with the n-state run: the t_s search and the sound start's level.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "lib/poly/polynomial.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/atrm.h"

namespace lyapkit::internal {

// [t_used, t_s] of one expansion: t = 0 is checked first only when `check_start` (its failure
// gives t_s = t_used = 0); t_s < 0 when every step up to t_max passed (t_used the last one).
struct TimeBracket {
  double t_used = 0, t_s = -1;
};
TimeBracket first_failing_time(const AtrmTimeSearch& search, bool check_start,
                               const std::function<bool(double)>& passes);

// k0 of the sound default start (paper §IV.D, our default): `k0` when given, else margin ·
// start_level (kDefaultMargin without a margin). Throws Error("atrm: ...") when the start's level
// is not verified (`why` says why) or k0 is at or above it.
double sound_start_k0(std::optional<double> start_level, const std::string& why,
                      std::optional<double> k0, std::optional<double> margin);

// ATRM of the built-in with validated options (the sound start's Q = I; the paper mode for a
// start that is not strictly Lyapunov near the origin: t_s where {V_t = k0} touches {V̇_t = 0}
// anew), its real CCT, and the prover's decision on the reported region (certify.h's 2-state
// prover).
AtrmResult atrm_2d(const GflModel& model, const AtrmOptions& options);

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

}  // namespace lyapkit::internal
