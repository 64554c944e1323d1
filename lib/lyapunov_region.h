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
#include <memory>
#include <optional>
#include <vector>

#include "lib/poly/polynomial.h"
#include "lib/units.h"

namespace lyapkit {

class Polynomial2;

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
std::vector<double> level_domain(const Polynomial& V, double radius);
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

// x − equilibrium, wrapped to (−P/2, P/2] when the state has a period P (the generated
// NAME_x1 and NAME_shift do the same operations).
double shifted_coordinate(double x, double equilibrium, const std::optional<double>& period);
// shifted_coordinate of every state (periods empty: none is periodic).
Eigen::VectorXd shifted_state(const Eigen::VectorXd& x, const Eigen::VectorXd& equilibrium,
                              const std::vector<std::optional<double>>& periods);

// The region of V at level c in shifted coordinates y = shifted_state(x): the built-in GFL is
// equilibrium (δ_s, 0), periods {2π, none} (none without the wrap) and the level search's box
// domain; a model file's V its SEP, its states' periods and level_domain(V, radius). For 2 states
// V is evaluated by the 2-state kernel (Polynomial2, lib/poly/two_variable_internal.h: the
// 2-argument header's arithmetic, bit for bit), its layout made once with the region; otherwise by
// Polynomial.
class LyapunovRegion {
 public:
  LyapunovRegion(Polynomial V, double c, Eigen::VectorXd equilibrium,
                 std::vector<std::optional<double>> periods, std::vector<double> domain);

  const Polynomial V;                                // no terms of degree < 2
  const double c;                                    // critical level
  const Eigen::VectorXd equilibrium;                 // absolute states of the SEP
  const std::vector<std::optional<double>> periods;  // per state; empty: no state is periodic
  const std::vector<double> domain;  // {y : yᵀ D y ≤ 1}, row-major n × n (box_domain, level_domain)

  // V at absolute states x.
  double value(const Eigen::VectorXd& x) const;
  // y in the domain, and the SEP itself or segment_verdict(V along y) = kInside. Throws Error
  // naming the field if V has terms of degree < 2 or the equilibrium, periods or domain do not
  // match V's states.
  bool contains(const Eigen::VectorXd& x) const;

 private:
  std::shared_ptr<const Polynomial2> v2_;  // n = 2: V in the 2-state layout
};

}  // namespace lyapkit
