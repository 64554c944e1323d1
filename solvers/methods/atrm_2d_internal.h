// The steps of ATRM (solvers/methods/atrm.h) that only the built-in GFL converter's 2-state run
// has: the start region in its box, the paper mode's level-curve reading of t_s for a start that
// is not a Lyapunov function, the eCCT by the level crossing of V, and the adaptive level.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "lib/poly/polynomial.h"
#include "lib/poly/polynomial2_internal.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/atrm.h"

namespace lyapkit::internal {

// One level check of the t_s search: V_t at t, its verified critical level (> 0) and why it
// failed ("" when it passed).
struct AtrmVisit {
  double t;
  bool pass;
  std::optional<double> c;
  Polynomial V;
  std::string failure;
};

// −(AᵀP + PA) is positive definite for V0 = xᵀPx (2 states).
bool strictly_lyapunov(const Eigen::MatrixXd& A, const Polynomial& V0);

// Throws Error("atrm: ...") unless the start region {V0 ≤ k0} lies in the level search's box,
// where every check looks, and reaches past its resolution.
void require_start_in_box(const Polynomial& V0, double k0, const CriticalLevelOptions& box);

// The paper-mode reading of "V̇_t = 0 and V_t = k0 touch": sign changes of V̇_t = ∇V_t·f
// along the level curve {V_t = k0} (first crossing on each of o.rays rays from the origin,
// bisected). A tangency that touches {V̇_t = 0} adds two; −1 when the curve leaves the box.
int level_curve_sign_changes(const Polynomial& V, const VectorField& f, double k0,
                             const CriticalLevelOptions& o);

// {V < c} as the eCCT's region, left where V crosses c (V evaluated in the 2-state layout).
EcctRegion box_level_region(const Polynomial& V, double c);

// Adaptive level (sound mode): the largest {V_t < c*(t)} among the visited t (areas on the rays of
// `search_level`), re-checked with `check_level`, and its eCCT.
void adaptive_level(const FaultScenario& scenario, const AtrmOptions& options, const VectorField& f,
                    AtrmExpansion& x, const std::vector<AtrmVisit>& visits,
                    const CriticalLevelOptions& search_level,
                    const CriticalLevelOptions& check_level);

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
