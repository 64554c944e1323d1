// The estimated stability region of a polynomial Lyapunov function V with critical level c
// (Fig. 6: inside → no reset), as the level search sampled it (solvers/level/critical_level.h; not
// a proof, see solvers/certify/certify.h): the states y (shifted coordinates) of the domain the
// level was searched on with V(s·y) ≤ c and V(s·y) > 0 for every s ∈ (0, 1], i.e. the origin's
// star-shaped part of {V ≤ c} where V is positive definite. A plain V ≤ c test would also
// accept the far-away valleys where a truncated polynomial dips below c (or below 0) outside
// its domain. The whole segment is tested, not samples of it (segment_verdict), so a narrow
// peak of V above c between samples rejects too. The generated evaluator's segment test
// performs the same operations (solvers/emit/evaluator_codegen.h).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "lib/poly/polynomial.h"
#include "lib/poly/polynomial_n.h"
#include "lib/units.h"

namespace lyapkit {

// The default domain of the level search, shared with solvers/critical_level*.h: the 2-state
// search rays r·(delta_max cos θ, omega_max sin θ), r ≤ 1 (CriticalLevelOptions), and the
// n-state rays yᵀP y ≤ radius² with P V's quadratic part (CriticalLevelOptions, metric rays).
inline constexpr double kLevelDeltaMax = 2.0 * kPi;  // rad
inline constexpr double kLevelOmegaMax = 60.0;       // rad/s
inline constexpr double kLevelRadius = 10.0;         // in units of sqrt(V_2)

// The domain {y : yᵀ D y ≤ 1} as D (row-major, n × n): the ellipse of the 2-state search box,
// and the n-state search ellipsoid of V (P / radius², P from quadratic_form; throws Error if V
// has fewer than 2 variables).
std::vector<double> box_domain(double delta_max, double omega_max);
std::vector<double> level_domain(const PolynomialN& V, double radius);
// yᵀ D y ≤ 1, as Σ_i Σ_j (D_ij y_i) y_j in this order (false for NaN).
bool in_domain(const std::vector<double>& domain, const double* y, int n);

// The budget of segment_verdict: subintervals of [0, 1] down to width 2^-kSegmentDepth, at
// most kSegmentNodes of them examined. Each costs a de Casteljau split of p and q below
// (m(m+1)/2 + (m−2)(m−1)/2 averages, m the degree), so the worst case is about kSegmentNodes
// splits ≈ kSegmentNodes·(m + 1)/2 evaluations of V on the segment by Horner (2200 for m = 16).
inline constexpr int kSegmentDepth = 24, kSegmentNodes = 256;

enum class SegmentVerdict {
  kInside,       // p ≤ c and q > 0 on the whole of [0, 1]
  kAboveLevel,   // some s with V(s·y) > c (an endpoint of a subinterval)
  kNotPositive,  // some s > 0 with V(s·y) ≤ 0
  kUndecided,    // the budget ran out before either was shown (outside, to be safe)
};

// The test of the segment s·y, s ∈ [0, 1], from the coefficients v[m] = V_m(y) of
// p(s) = V(s·y) = Σ v[m] s^m (m ≥ 2, v[0] = v[1] = 0): p − c and q(s) = p(s)/s² in Bernstein
// form on [0, 1] (their values lie between their coefficients' min and max, the ends are
// values), subintervals split in halves depth first from s = 0 until every one has all
// coefficients of p − c ≤ 0 and of q > 0, or an end shows p > c or q ≤ 0, or the budget runs
// out. The generated header performs the same operations in the same order.
SegmentVerdict segment_verdict(const std::vector<double>& v, double c);
// The binomial coefficient C(n, k) as a double (exact for n ≤ 62), by which the Bernstein
// conversion of segment_verdict divides.
double binomial(int n, int k);

// δ − δ_s, wrapped to (−π, π] when `wrap` (the generated NAME_x1 does the same operations).
double shifted_delta(double delta, double sep_delta, bool wrap = true);

struct LyapunovRegion {
  Polynomial2 V;         // shifted coordinates x1 = δ − δ_s, x2 = ω; no terms of degree < 2
  double c = 0;          // critical level
  double sep_delta = 0;  // δ_s, rad
  bool wrap = true;      // δ − δ_s wrapped to (−π, π]
  // The domain the level was searched on, in (x1, x2) (default: CriticalLevelOptions' box).
  std::vector<double> domain = box_domain(kLevelDeltaMax, kLevelOmegaMax);

  // V at absolute PLL coordinates (δ rad, ω rad/s).
  double value(double delta, double omega) const;
  // Whether (δ, ω) lies in the region: y = (x1, ω) in the domain, and the SEP itself or
  // segment_verdict(V along y) = kInside. Throws Error if V has terms of degree < 2.
  bool contains(double delta, double omega) const;
};

// x − equilibrium, each state with a period P wrapped to (−P/2, P/2] (the generated
// NAME_shift does the same operations).
Eigen::VectorXd shifted_state(const Eigen::VectorXd& x, const Eigen::VectorXd& equilibrium,
                              const std::vector<std::optional<double>>& periods);

// The same region for n states (a model file's V, shifted coordinates y = x − equilibrium).
struct LyapunovRegionN {
  PolynomialN V;  // no terms of degree < 2
  double c = 0;
  Eigen::VectorXd equilibrium;                 // absolute states of the SEP
  std::vector<std::optional<double>> periods;  // per state; empty: no state is periodic
  double radius = kLevelRadius;  // the level's search radius (CriticalLevelOptions::radius)

  // V at absolute states x.
  double value(const Eigen::VectorXd& x) const;
  // y in level_domain(V, radius), and the SEP itself or segment_verdict(V along y) = kInside.
  // Throws Error if V has terms of degree < 2.
  bool contains(const Eigen::VectorXd& x) const;
};

}  // namespace lyapkit
