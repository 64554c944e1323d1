#include "solvers/atrm.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "lib/error.h"
#include "lib/stopwatch.h"
#include "lib/units.h"
#include "solvers/cct.h"
#include "symbolic/atrm.h"
#include "symbolic/dynamics.h"

namespace lyapkit {
namespace {

Eigen::Matrix2d gram(const Polynomial2& V) {
  Eigen::Matrix2d P;
  P << V.at(2, 0), V.at(1, 1) / 2, V.at(1, 1) / 2, V.at(0, 2);
  return P;
}

// The paper-mode reading of "V̇_t = 0 and V_t = k0 touch": sign changes of V̇_t = ∇V_t·f
// along the level curve {V_t = k0} (first crossing on each of o.rays rays from the origin,
// bisected). A tangency that touches {V̇_t = 0} adds two; −1 when the curve leaves the box.
int level_curve_sign_changes(const Polynomial2& V, const VectorField& f, double k0,
                             const CriticalLevelOptions& o) {
  int changes = 0, first = -1, last = -1;
  for (int k = 0; k < o.rays; ++k) {
    const double theta = 2.0 * kPi * k / o.rays;
    const auto r = level_crossing(V, k0, theta, o);
    if (!r) return -1;
    const Eigen::Vector2d x(*r * o.delta_max * std::cos(theta), *r * o.omega_max * std::sin(theta));
    const int sign = V.gradient(x[0], x[1]).dot(f(x)) >= 0 ? 1 : 0;
    if (first < 0) first = sign;
    if (last >= 0 && sign != last) ++changes;
    last = sign;
  }
  if (last != first) ++changes;
  return changes;
}

struct Visit {
  double t;
  bool pass;
  std::optional<double> c;  // verified critical level (sound mode)
  Polynomial2 V;
};

void validate(const AtrmOptions& o) {
  if (o.degrees.empty()) throw Error("atrm: --degrees needs at least one degree");
  int previous = kMinAtrmDegree;
  for (int n : o.degrees) {
    if (n < kMinAtrmDegree || n > kMaxAtrmDegree)
      throw Error(
          fmt::format("atrm: degree must be {}..{}, got {}", kMinAtrmDegree, kMaxAtrmDegree, n));
    if (n < previous)
      throw Error(fmt::format("atrm: degrees must not decrease, got {} after {}", n, previous));
    previous = n;
  }
  if (o.v0) {
    const auto& v = *o.v0;
    if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && v[0] > 0 &&
          4 * v[0] * v[2] - v[1] * v[1] > 0))
      throw Error(
          fmt::format("atrm: --v0 a,b,c must be positive definite (a > 0, 4ac > b^2), got {},{},{}",
                      v[0], v[1], v[2]));
    if (!o.k0) throw Error("atrm: --v0 needs --k0 (the level of the start region)");
  }
  if (o.k0 && !(std::isfinite(*o.k0) && *o.k0 > 0))
    throw Error(fmt::format("atrm: --k0 must be > 0, got {}", *o.k0));
  if (!(o.margin > 0 && o.margin < 1))
    throw Error(fmt::format("atrm: margin must be in (0, 1), got {}", o.margin));
  if (!(o.t_first > 0 && o.growth > 1 && o.t_max > o.t_first && o.t_tol > 0))
    throw Error("atrm: need t_first > 0, growth > 1, t_max > t_first and t_tol > 0");
}

}  // namespace

CriticalLevelOptions AtrmOptions::cheap_level_options() {
  CriticalLevelOptions o;
  o.rays = 144;
  o.radial_resolution = 2.5e-3;
  o.refine_starts = 3;
  o.verify_rays = 288;
  return o;
}

AtrmResult atrm(const GflModel& model, const AtrmOptions& options) {
  validate(options);
  const StageModel& post = model.stage(Stage::kPostFault);
  const VectorField f = post_fault_field(model);
  const int max_degree = options.degrees.back();
  const TaylorSystem system = taylor_gfl(post, model.sep_delta(), {std::max(1, max_degree - 1)});
  const Eigen::Matrix2d A = system.linear_part();

  AtrmResult result;
  if (options.v0) {
    result.V0 = Polynomial2(2);
    result.V0.at(2, 0) = (*options.v0)[0];
    result.V0.at(1, 1) = (*options.v0)[1];
    result.V0.at(0, 2) = (*options.v0)[2];
  } else {
    result.V0 = quadratic_lyapunov(A, Eigen::Matrix2d::Identity());
  }
  // Strict Lyapunov near the origin: −(AᵀP + PA) positive definite.
  const Eigen::Matrix2d P = gram(result.V0);
  const Eigen::Matrix2d Qdot = -(A.transpose() * P + P * A);
  const bool locally_strict = Qdot(0, 0) > 0 && Qdot.determinant() > 0;
  if (locally_strict) {
    const CriticalLevelResult start = critical_level(result.V0, f, options.final_level);
    result.start_level = start.c;
    result.start_verified = start.c && start.verified;
    if (!result.start_verified)
      throw Error("atrm: the start function's critical level could not be verified (" +
                  start.message + ")");
    result.k0 = options.k0 ? *options.k0 : options.margin * *start.c;
    if (result.k0 >= *start.c)
      throw Error(fmt::format(
          "atrm: --k0 {} is at or above the start function's critical level {:.6g}; choose k0 "
          "below it",
          result.k0, *start.c));
    result.sound_start = true;
  } else {
    result.k0 = *options.k0;
  }

  if (options.estimate_cct) result.cct = real_cct(model, options.ecct.cct).cct;

  int start_changes = 0;  // paper mode: sign changes of V̇ on {V_t = k0} at the very start
  Polynomial2 V_start = result.V0;
  for (size_t e = 0; e < options.degrees.size(); ++e) {
    const Stopwatch clock;
    const int N = options.degrees[e];
    AtrmExpansion x;
    x.degree = N;
    x.level = result.k0;
    const AtrmMatrix B = atrm_matrix_exact(system, N);
    const AtrmSolution sol(B, A, atrm_pack(V_start, N));  // eq. (17): padded with zeros
    x.closed_form_terms = sol.terms();

    std::vector<Visit> visits;
    CriticalLevelOptions paper_rays = options.search_level;
    paper_rays.rays = 1440;
    auto check = [&](double t) {
      Visit v{t, false, std::nullopt, sol.polynomial(t)};
      if (result.sound_start) {
        const CriticalLevelResult c = critical_level(v.V, f, options.search_level);
        if (c.c && c.verified && *c.c > 0) v.c = c.c;
        v.pass = v.c && *v.c >= result.k0;
      } else {
        const int changes = level_curve_sign_changes(v.V, f, result.k0, paper_rays);
        if (t == 0.0) start_changes = changes;
        v.pass = changes >= 0 && changes <= start_changes;
      }
      ++x.level_evaluations;
      visits.push_back(v);
      return v.pass;
    };
    // The start of an expansion is the previous V (known to pass), except the very first.
    double lo = 0, hi = -1;
    if (e == 0 && !check(0.0)) {
      hi = 0;
    } else {
      for (double t = options.t_first; t <= options.t_max; t *= options.growth) {
        if (check(t)) {
          lo = t;
        } else {
          hi = t;
          break;
        }
      }
    }
    if (hi < 0) {
      x.t_s = x.t_used = lo;
    } else {
      x.t_s_found = true;
      while (hi - lo > options.t_tol) {
        const double mid = 0.5 * (lo + hi);
        (check(mid) ? lo : hi) = mid;
      }
      x.t_s = hi;
      x.t_used = lo;
    }
    // The last expansion gets the full check; earlier ones the search's (cheaper) one.
    const CriticalLevelOptions& check_level =
        e + 1 == options.degrees.size() ? options.final_level : options.search_level;
    auto finish = [&](double t_used) {
      x.t_used = t_used;
      x.V = sol.polynomial(t_used);
      x.check = critical_level(x.V, f, check_level);
      x.certified = x.check.c && x.check.verified && *x.check.c >= result.k0;
      x.area = sublevel_area(x.V, result.k0, check_level);
      const auto field = [&V = x.V](const Vec2& y) { return V.value(y[0], y[1]); };
      if (options.estimate_cct) {
        x.ecct = estimated_cct(model, field, result.k0, options.ecct);
        if (x.ecct && result.cct) x.error = (*result.cct - *x.ecct) / *result.cct;
        x.conservative = x.certified && x.ecct && result.cct && *x.ecct <= *result.cct;
      }
    };
    finish(x.t_used);
    // Monotone guard: an expansion never ends worse than its start (t = 0 is the previous
    // expansion's V, padded), so a later region that fails the full check, or estimates a
    // shorter CCT (a smaller region when no CCT is estimated), falls back to t = 0.
    if (e > 0 && x.t_used > 0) {
      const AtrmExpansion& prev = result.expansions.back();
      const bool shrank = options.estimate_cct ? prev.ecct && (!x.ecct || *x.ecct < *prev.ecct)
                                               : x.area < prev.area;
      const bool worse = (prev.certified && !x.certified) || shrank;
      if (worse) {
        finish(0.0);
        x.fell_back = true;
      }
    }

    // Adaptive level: the largest {V_t < c*(t)} among the visited t (sound mode only).
    if (result.sound_start && options.adaptive) {
      const Visit* best = nullptr;
      for (const auto& v : visits) {
        if (!v.c) continue;
        const double area = sublevel_area(v.V, *v.c, options.search_level);
        if (!x.adaptive_area || area > *x.adaptive_area) {
          x.adaptive_area = area;
          best = &v;
        }
      }
      if (best) {
        const CriticalLevelResult c = critical_level(best->V, f, check_level);
        x.adaptive_t = best->t;
        if (c.c && c.verified && *c.c > 0) {
          x.adaptive_certified = true;
          x.adaptive_level = *c.c;
          x.adaptive_area = sublevel_area(best->V, *c.c, check_level);
          if (options.estimate_cct) {
            const Polynomial2 W = best->V;
            x.adaptive_ecct = estimated_cct(
                model, [&W](const Vec2& y) { return W.value(y[0], y[1]); }, *c.c, options.ecct);
          }
        } else {
          x.adaptive_area.reset();
        }
      }
    }
    V_start = x.V;
    x.seconds = clock.seconds();
    result.expansions.push_back(std::move(x));
  }
  const AtrmExpansion& last = result.expansions.back();
  result.certified = last.certified;
  result.conservative = last.conservative;
  result.message =
      result.sound_start
          ? fmt::format("sound start V0 = xᵀPx (AᵀP + PA = −I), k0 = {:.6g}", result.k0)
          : fmt::format(
                "V0 is not a Lyapunov function (V̇0 quadratic part indefinite, V̇0 > 0 on {} "
                "arc(s) of {{V0 = k0}}); t_s read as the first t at which {{V_t = k0}} touches "
                "{{V̇_t = 0}} anew (more sign changes of V̇_t along the level curve than the {} "
                "at the start); {}",
                positive_vdot_arcs(result.V0, result.k0, f).size(), start_changes,
                result.certified ? "final region passes the level check"
                                 : "final region fails the level check: uncertified");
  return result;
}

std::vector<PositiveArc> positive_vdot_arcs(const Polynomial2& V0, double k0, const VectorField& f,
                                            int samples) {
  const double sigma = std::sqrt(V0.at(2, 0) / V0.at(0, 2));
  std::vector<PositiveArc> arcs;
  bool open = false;
  for (int k = 0; k <= samples; ++k) {
    const double theta = 2.0 * kPi * k / samples;
    const Eigen::Vector2d d(std::cos(theta), sigma * std::sin(theta));
    const double r = std::sqrt(k0 / V0.value(d[0], d[1]));
    const Eigen::Vector2d x = r * d;
    const double vdot = V0.gradient(x[0], x[1]).dot(f(x));
    if (vdot >= 0 && k < samples) {
      if (!open) arcs.push_back({theta, theta, x, vdot});
      open = true;
      auto& a = arcs.back();
      a.theta_end = theta;
      if (vdot > a.max_vdot) {
        a.max_vdot = vdot;
        a.worst = x;
      }
    } else {
      open = false;
    }
  }
  return arcs;
}

}  // namespace lyapkit
