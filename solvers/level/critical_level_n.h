// Critical level of an n-state polynomial Lyapunov candidate (the n-state counterpart of
// solvers/level/critical_level.h): c = min { V(x) : V̇(x) = ∇V·f(x) = 0, x ≠ 0 } with the true
// dynamics f, as the first roots of V̇ on rays from the origin in deterministic, quasi-uniform
// directions of the sphere in the metric of the linearisation (V's quadratic part, the
// Lyapunov matrix of A), refined with NLopt, then checked on a denser set of directions. The
// region is the star-shaped part of {V < c}, as in 2 states.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>

#include "lib/lyapunov_region.h"
#include "lib/poly/polynomial_n.h"
#include "lib/system.h"
#include "solvers/level/critical_level_status.h"

namespace lyapkit {

// ẋ = f(x) in shifted coordinates (the equilibrium at the origin).
using VectorFieldN = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// `system` in x − equilibrium; `system` must outlive the field. Throws Error if equilibrium has
// the wrong size.
VectorFieldN shifted_field(const System& system, const Eigen::VectorXd& equilibrium);

struct CriticalLevelNOptions {
  // Rays x = r·T u with |u| = 1 and xᵀP x = r² (P from V's quadratic part), r ≤ radius.
  double radius = kLevelRadius;     // search radius, in units of sqrt(V_2)
  int directions = 2000;            // search directions (2 states: evenly spaced angles)
  int verify_directions = 8000;     // check directions, a different quasi-uniform set
  double r_min = 1e-3;              // relative to radius; below it V̇ < 0 is left to V_2
  double radial_growth = 0.05;      // relative step near the origin
  double radial_resolution = 1e-3;  // largest step, relative to radius
  int refine_starts = 8;  // best directions refined by NLopt (direction, then min V on V̇ = 0)
  // Throws Error naming the field for a value out of range (non-finite, ≤ 0, too few rays).
  void validate(const char* where) const;
};

struct CriticalLevelNResult {
  std::optional<double> c;  // empty with kNoCriticalPoint
  Eigen::VectorXd x_star;   // minimiser (V̇ = 0, V = c), shifted
  bool verified = false;
  CriticalLevelStatus status = CriticalLevelStatus::kNoCriticalPoint;
  std::string message;
  int rechecks = 0;  // check passes that found a lower candidate between the search rays
};

// Throws Error for bad options, V of degree < 2 or with a quadratic part that is not positive
// definite, or a missing vector field; NLopt failures are translated to Error.
CriticalLevelNResult critical_level_n(const PolynomialN& V, const VectorFieldN& f,
                                      const CriticalLevelNOptions& options = {});

// Area (product of the two states' units) of the origin's star-shaped part of {V < c} for a
// 2-state V: ½·|det T|·∫ r_c(θ)² dθ over options.verify_directions rays x = r·T u(θ) of the
// metric above, r_c the first crossing of c (a march in steps of radial_resolution·radius,
// bisected), or a local maximum of V within 0.1% below c (a ray grazing the level's critical
// point); options.radius if neither is reached. Throws Error for bad options, a V that has not 2
// states, or a quadratic part that is not positive definite.
double sublevel_area_n(const PolynomialN& V, double c, const CriticalLevelNOptions& options = {});

// `count` deterministic quasi-uniform unit vectors of R^n (n = 2: angles 2π(k + offset)/count;
// n = 3: the spherical Fibonacci lattice; n ≥ 4: Roberts' R_n low-discrepancy sequence through
// the inverse normal distribution).
// `offset` in [0, 1) shifts the set (the check uses another than the search).
std::vector<Eigen::VectorXd> sphere_directions(int n, int count, double offset);

}  // namespace lyapkit
