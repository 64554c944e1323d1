#include "solvers/methods/atrm_2d_internal.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>

#include "lib/error.h"
#include "lib/poly/two_variable_internal.h"
#include "lib/units.h"
#include "solvers/level/critical_level.h"

namespace lyapkit::internal {
namespace {

// P of V = xᵀPx from V's quadratic part (a, b, c of a x1² + b x1x2 + c x2²).
Eigen::Matrix2d gram(const Polynomial& V) {
  const std::vector<double>& q = V.part(2);
  Eigen::Matrix2d P;
  P << q[0], q[1] / 2, q[1] / 2, q[2];
  return P;
}

}  // namespace

bool strictly_lyapunov(const Eigen::MatrixXd& A, const Polynomial& V0) {
  const Eigen::Matrix2d a = A, P = gram(V0);
  const Eigen::Matrix2d Qdot = -(a.transpose() * P + P * a);
  return Qdot(0, 0) > 0 && Qdot.determinant() > 0;
}

void require_start_in_box(const Polynomial& V0, double k0, const CriticalLevelOptions& box) {
  const Eigen::Matrix2d P = gram(V0);
  const double a = P(0, 0), c = P(1, 1), det = P.determinant();
  const double x1 = std::sqrt(k0 * c / det), x2 = std::sqrt(k0 * a / det);
  if (!(x1 <= box.delta_max && x2 <= box.omega_max))
    throw Error(fmt::format(
        "atrm: the start region {{V0 <= k0}} reaches |x1| = {:.4g} rad, |x2| = {:.4g} rad/s, "
        "beyond the search box |x1| <= {:.4g} rad, |x2| <= {:.4g} rad/s; lower k0",
        x1, x2, box.delta_max, box.omega_max));
  if (!(x1 >= box.r_min * box.delta_max && x2 >= box.r_min * box.omega_max))
    throw Error(fmt::format(
        "atrm: the start region {{V0 <= k0}} reaches only |x1| = {:.4g} rad, |x2| = {:.4g} "
        "rad/s, below the level search's resolution {:.4g} rad, {:.4g} rad/s; raise k0",
        x1, x2, box.r_min * box.delta_max, box.r_min * box.omega_max));
}

int level_curve_sign_changes(const Polynomial& V, const VectorField& f, double k0,
                             const CriticalLevelOptions& o) {
  const Polynomial2 dense = dense2(V, "atrm");
  int changes = 0, first = -1, last = -1;
  for (int k = 0; k < o.rays; ++k) {
    const double theta = 2.0 * kPi * k / o.rays;
    const auto r = level_crossing(V, k0, theta, o);
    if (!r) return -1;
    const Eigen::Vector2d x(*r * o.delta_max * std::cos(theta), *r * o.omega_max * std::sin(theta));
    const int sign = dense.gradient(x[0], x[1]).dot(f(x)) >= 0 ? 1 : 0;
    if (first < 0) first = sign;
    if (last >= 0 && sign != last) ++changes;
    last = sign;
  }
  if (last != first) ++changes;
  return changes;
}

EcctRegion box_level_region(const Polynomial& V, double c) {
  return EcctRegion::level_crossing(
      [W = dense2(V, "atrm")](const Vec2& y) { return W.value(y[0], y[1]); }, c);
}

void adaptive_level(const FaultScenario& scenario, const AtrmOptions& options, const VectorField& f,
                    AtrmExpansion& x, const std::vector<AtrmVisit>& visits,
                    const CriticalLevelOptions& search_level,
                    const CriticalLevelOptions& check_level) {
  const AtrmVisit* best = nullptr;
  for (const auto& v : visits) {
    if (!v.c) continue;
    const double area = sublevel_area(v.V, *v.c, search_level);
    if (!x.adaptive_area || area > *x.adaptive_area) {
      x.adaptive_area = area;
      best = &v;
    }
  }
  if (!best) return;
  const CriticalLevelResult c = critical_level(best->V, f, check_level);
  x.adaptive_t = best->t;
  if (!(c.c && c.verified && *c.c > 0)) {
    x.adaptive_area.reset();
    return;
  }
  x.adaptive_sampled = true;
  x.adaptive_level = *c.c;
  x.adaptive_area = sublevel_area(best->V, *c.c, check_level);
  if (options.estimate_cct)
    x.adaptive_ecct = estimated_cct(scenario, box_level_region(best->V, *c.c), options.ecct);
}

std::vector<PositiveArc> positive_vdot_arcs(const Polynomial2& V0, double k0, const VectorField& f,
                                            int samples) {
  const double a = V0.degree() == 2 ? V0.at(2, 0) : 0, b = V0.degree() == 2 ? V0.at(1, 1) : 0,
               c = V0.degree() == 2 ? V0.at(0, 2) : 0;
  if (!(a > 0 && std::isfinite(4 * a * c - b * b) && 4 * a * c - b * b > 0))
    throw Error("positive_vdot_arcs: V0 must be a positive definite quadratic form");
  if (!(std::isfinite(k0) && k0 > 0))
    throw Error(fmt::format("positive_vdot_arcs: k0 must be a finite number > 0, got {}", k0));
  if (samples < 8) throw Error("positive_vdot_arcs: samples must be >= 8");
  const double sigma = std::sqrt(a / c);
  const auto point = [&](double theta) {
    const Eigen::Vector2d d(std::cos(theta), sigma * std::sin(theta));
    return Eigen::Vector2d(std::sqrt(k0 / V0.value(d[0], d[1])) * d);
  };
  const auto vdot = [&](double theta) {
    const Eigen::Vector2d x = point(theta);
    return V0.gradient(x[0], x[1]).dot(f(x));
  };
  // The sign change of V̇0 between a negative angle and a non-negative one, bisected; returns
  // the non-negative side.
  const auto edge = [&](double negative, double positive) {
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (negative + positive);
      (vdot(mid) >= 0 ? positive : negative) = mid;
    }
    return positive;
  };
  const double step = 2.0 * kPi / samples;
  std::vector<PositiveArc> arcs;
  bool open = false;
  for (int k = 0; k <= samples; ++k) {
    const double theta = step * k;
    const double v = vdot(theta);
    if (v >= 0 && k < samples) {
      if (!open) {
        const double begin = vdot(theta - step) < 0 ? edge(theta - step, theta) : theta;
        arcs.push_back({begin, theta, point(begin), point(theta), point(theta), v});
      }
      open = true;
      auto& arc = arcs.back();
      arc.theta_end = theta;
      if (v > arc.max_vdot) {
        arc.max_vdot = v;
        arc.worst = point(theta);
      }
    } else if (open) {
      auto& arc = arcs.back();
      arc.theta_end = edge(theta, arc.theta_end);
      arc.end = point(arc.theta_end);
      open = false;
    }
  }
  return arcs;
}

}  // namespace lyapkit::internal
