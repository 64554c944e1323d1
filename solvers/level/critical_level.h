// Critical level of a polynomial Lyapunov candidate (SPEC §4, Zubov "Critical level"):
// c = min { V(x) : V̇(x) = ∇V·f(x) = 0, x ≠ 0 } with the TRUE dynamics f, restricted to the
// origin's connected component of {V < c}. Candidates are the first roots of V̇ on rays from
// the origin (robust against thin V̇ ≥ 0 slivers), refined over the angle and with NLopt, and
// the sublevel set is then checked along rays.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "lib/lyapunov_region.h"
#include "lib/poly/polynomial.h"
#include "lib/units.h"
#include "solvers/level/critical_level_status.h"
#include "solvers/level/vector_field.h"

namespace lyapkit {

// The post-fault stage of the model as a vector field in shifted coordinates, with its batch
// form (StageModel::rhs_batch).
VectorField post_fault_field(const GflModel& model);

// Bounds of CriticalLevelOptions::rays and verify_rays: the work is linear in them.
inline constexpr int kMinLevelRays = 8, kMaxLevelRays = 100000;
inline constexpr int kMaxLevelThreads = 64;

struct CriticalLevelOptions {
  int rays = 720;  // angles of the candidate search, kMinLevelRays..kMaxLevelRays
  // A ray is r·(delta_max cos θ, omega_max sin θ), r ∈ [r_min, 1], sampled with steps
  // min(radial_growth·r, radial_resolution): coarse near the origin, where V̇ ≈ −φ < 0, and
  // uniformly fine where the V̇ = 0 set and thin slivers live. Sign changes are bisected.
  double delta_max = kLevelDeltaMax;  // rad
  double omega_max = kLevelOmegaMax;  // rad/s
  double r_min = 1e-3;                // below this V̇ < 0 is left to the quadratic part
  double radial_growth = 0.05;        // relative step near the origin
  double radial_resolution = 5e-4;    // largest step (units of r: 3e-3 rad, 0.03 rad/s)
  int refine_starts = 8;              // best rays refined over the angle and by NLopt
  int verify_rays = 1440;  // rays (offset from the search rays) of the sublevel check, as rays
  // Threads of critical_level (the rays, the refinements and the check rays are shared out; the
  // result does not depend on it), 1..kMaxLevelThreads.
  int threads = 2;

  // Throws Error("WHERE: FIELD must be ..., got X") unless rays and verify_rays are in
  // kMinLevelRays..kMaxLevelRays, delta_max and omega_max finite and > 0, r_min in (0, 1),
  // radial_growth in (0, 1], radial_resolution in [1e-6, 0.1], refine_starts in 0..rays and
  // threads in 1..kMaxLevelThreads.
  void validate(const char* where) const;
};

struct CriticalLevelResult {
  std::optional<double> c;                           // empty with kNoCriticalPoint
  Eigen::Vector2d x_star = Eigen::Vector2d::Zero();  // minimiser (V̇ = 0, V = c), shifted
  bool verified = false;
  CriticalLevelStatus status = CriticalLevelStatus::kNoCriticalPoint;
  std::string message;         // why c was chosen, or why the check failed
  int nlopt_improvements = 0;  // 1 when refinement lowered c below the best ray candidate
  int rechecks = 0;  // check passes that found a lower candidate (a sliver between search rays)
};

// Throws Error for bad options (validate) or a V of degree < 2; NLopt failures are translated to
// Error. f is called from options.threads threads at once.
CriticalLevelResult critical_level(const Polynomial2& V, const VectorField& f,
                                   const CriticalLevelOptions& options = {});

// First r (units of the ray r·(delta_max cos θ, omega_max sin θ)) where V reaches c on the
// ray at angle theta, bisected; empty when V < c up to r = 1. Throws Error for bad options.
std::optional<double> level_crossing(const Polynomial2& V, double c, double theta,
                                     const CriticalLevelOptions& options = {});

// Area (rad²/s) of the origin's star-shaped part of {V < c}: ½·δmax·ωmax·∫ r_c(θ)² dθ over
// options.verify_rays rays, r_c the first crossing of c (bisected; 1 if never reached). Throws
// Error for bad options.
double sublevel_area(const Polynomial2& V, double c, const CriticalLevelOptions& options = {});

// The boundary of that star-shaped part as a closed polyline in shifted coordinates (x1 rad,
// x2 rad/s): r_c(θ) on the same options.verify_rays rays (the search radius where c is never
// reached), the first point repeated at the end. Throws Error for bad options.
std::vector<Eigen::Vector2d> sublevel_boundary(const Polynomial2& V, double c,
                                               const CriticalLevelOptions& options = {});
// The same for any V(x) in shifted coordinates (e.g. ABLM's, solvers/gfl/ablm.h, which is not a
// polynomial), by the same ray march and bisection of the first crossing of c.
std::vector<Eigen::Vector2d> sublevel_boundary(
    const std::function<double(const Eigen::Vector2d&)>& V, double c,
    const CriticalLevelOptions& options = {});

}  // namespace lyapkit
