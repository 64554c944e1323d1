// Critical level of a polynomial Lyapunov candidate (SPEC §4, Zubov "Critical level"):
// c = min { V(x) : V̇(x) = ∇V·f(x) = 0, x ≠ 0 } with the TRUE dynamics f, restricted to the
// origin's connected component of {V < c}. Candidates are the first roots of V̇ on rays from
// the origin (robust against thin V̇ ≥ 0 slivers), refined with NLopt, and the sublevel set is
// then checked on a denser set of rays. The region is the star-shaped part of {V < c}.
//
// The rays are an option (LevelRays):
// - kBox (2 states, the built-in model's search): r·(delta_max cos θ, omega_max sin θ),
//   r ∈ [r_min, 1], on `rays` evenly spaced angles, refined over the angle, the field in batches;
// - kMetric (any n): x = r·T u with |u| = 1 and xᵀP x = r² (P from V's quadratic part, the
//   Lyapunov matrix of A), r ≤ radius, on `directions` quasi-uniform directions
//   (sphere_directions).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/lyapunov_region.h"
#include "lib/poly/polynomial.h"
#include "lib/system.h"
#include "solvers/level/critical_level_status.h"
#include "solvers/level/vector_field.h"

namespace lyapkit {

// The post-fault stage of `scenario` in shifted coordinates (the field holds what it needs):
// a stage with a SwingForm (the built-in's) with its batch form (sin and cos by sincos_batch),
// any other as shifted_field.
VectorField post_fault_field(const FaultScenario& scenario);

// `system` in x − equilibrium; `system` must outlive the field. Throws Error if equilibrium has
// the wrong size.
VectorField shifted_field(const System& system, const Eigen::VectorXd& equilibrium);

// Bounds of CriticalLevelOptions::rays and verify_rays: the work is linear in them.
inline constexpr int kMinLevelRays = 8, kMaxLevelRays = 100000;
inline constexpr int kMaxLevelDirections = 1000000;
inline constexpr int kMaxLevelThreads = 64;

enum class LevelRays { kBox, kMetric };

struct CriticalLevelOptions {
  LevelRays geometry = LevelRays::kBox;
  // kBox: the angles of the candidate search and of the sublevel check (offset from the search
  // rays), kMinLevelRays..kMaxLevelRays, and the box.
  int rays = 720;
  int verify_rays = 1440;
  double delta_max = kLevelDeltaMax;  // rad
  double omega_max = kLevelOmegaMax;  // rad/s
  // kMetric: the search radius (units of sqrt(V_2)) and the search and check directions (two
  // different quasi-uniform sets), 8..kMaxLevelDirections.
  double radius = kLevelRadius;
  int directions = 2000;
  int verify_directions = 8000;
  // Both: a ray is sampled for r ∈ [r_min, 1] (relative to the box or the radius) with steps
  // min(radial_growth·r, radial_resolution): coarse near the origin, where V̇ ≈ −φ < 0, and
  // uniformly fine where the V̇ = 0 set and thin slivers live. Sign changes are bisected.
  double r_min = 1e-3;              // below this V̇ < 0 is left to the quadratic part
  double radial_growth = 0.05;      // relative step near the origin
  double radial_resolution = 5e-4;  // largest step (box: 3e-3 rad, 0.03 rad/s); metric_rays: 1e-3
  int refine_starts = 8;            // best rays refined (angle or direction, then by NLopt)
  // kBox: threads of the search (the rays, the refinements and the check rays are shared out;
  // the result does not depend on it), 1..kMaxLevelThreads. The metric search runs on one.
  int threads = 2;

  // The box search of a swing-form model (the built-in's) on `rays` angles, the other options
  // their defaults.
  static CriticalLevelOptions box_rays(int rays = 720);
  // The defaults of the metric search (geometry kMetric, radial_resolution 1e-3).
  static CriticalLevelOptions metric_rays();

  // Throws Error("WHERE: FIELD must be ..., got X") unless rays and verify_rays are in
  // kMinLevelRays..kMaxLevelRays, directions and verify_directions in 8..kMaxLevelDirections,
  // delta_max, omega_max and radius finite and > 0, r_min in (0, 1), radial_growth in (0, 1],
  // radial_resolution in [1e-6, 0.1], refine_starts in 0..rays (kBox) or 0..directions
  // (kMetric) and threads in 1..kMaxLevelThreads.
  void validate(const char* where) const;
};

struct CriticalLevelResult {
  std::optional<double> c;  // empty with kNoCriticalPoint
  Eigen::VectorXd x_star;   // minimiser (V̇ = 0, V = c), shifted (kBox: (0, 0) without c)
  bool verified = false;
  CriticalLevelStatus status = CriticalLevelStatus::kNoCriticalPoint;
  std::string message;  // why c was chosen, or why the check failed
};

// Throws Error for bad options (validate), a V of degree < 2 or fewer than 2 variables, kBox
// with a V that has not 2 variables, kMetric with a quadratic part that is not positive
// definite, or a missing field; NLopt failures are translated to Error. f is called from
// options.threads threads at once.
CriticalLevelResult critical_level(const Polynomial& V, const VectorField& f,
                                   const CriticalLevelOptions& options = {});

// kBox: the first r (units of the ray r·(delta_max cos θ, omega_max sin θ)) where the 2-state
// V reaches c on the ray at angle theta, bisected; empty when V < c up to r = 1. Throws Error
// for bad options, kMetric, or a V that has not 2 variables.
std::optional<double> level_crossing(const Polynomial& V, double c, double theta,
                                     const CriticalLevelOptions& options = {});

// Area (product of the two states' units) of the origin's star-shaped part of {V < c} for a
// 2-state V: ½·|det J|·∫ r_c(θ)² dθ over the check rays, r_c the first crossing of c, J the
// ray map.
// - kBox: J = diag(delta_max, omega_max), verify_rays rays, r_c bisected from the ray march of
//   the search (1 if never reached).
// - kMetric: J = T, verify_directions rays, r_c from a march in steps of
//   radial_resolution·radius (bisected), or a local maximum of V within 0.1% below c (a ray
//   grazing the level's critical point); radius if neither is reached.
// Throws Error for bad options, a V that has not 2 states, or (kMetric) a quadratic part that
// is not positive definite.
double sublevel_area(const Polynomial& V, double c, const CriticalLevelOptions& options = {});

// kBox: the boundary of that star-shaped part as a closed polyline in shifted coordinates (x1
// rad, x2 rad/s): r_c(θ) on the same verify_rays rays (the search radius where c is never
// reached), the first point repeated at the end. Throws Error for bad options, kMetric, or a V
// that has not 2 variables.
std::vector<Eigen::Vector2d> sublevel_boundary(const Polynomial& V, double c,
                                               const CriticalLevelOptions& options = {});
// The same for any V(x) in shifted coordinates (e.g. ABLM's, solvers/gfl/ablm.h, which is not a
// polynomial), by the same ray march and bisection of the first crossing of c.
std::vector<Eigen::Vector2d> sublevel_boundary(
    const std::function<double(const Eigen::Vector2d&)>& V, double c,
    const CriticalLevelOptions& options = {});

// `count` deterministic quasi-uniform unit vectors of R^n (n = 2: angles 2π(k + offset)/count;
// n = 3: the spherical Fibonacci lattice; n ≥ 4: Roberts' R_n low-discrepancy sequence through
// the inverse normal distribution).
// `offset` in [0, 1) shifts the set (the check uses another than the search).
std::vector<Eigen::VectorXd> sphere_directions(int n, int count, double offset);

}  // namespace lyapkit
