#include "solvers/methods/atrm_2d_internal.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/poly/two_variable.h"
#include "lib/stopwatch.h"
#include "lib/units.h"
#include "solvers/certify/certify.h"
#include "solvers/flow/cct.h"
#include "symbolic/atrm.h"
#include "symbolic/dynamics.h"

namespace lyapkit::internal {
namespace {

// A closed-form residual above this (relative) is reported with t_s: the exponential sum
// cancels badly there (its terms are much larger than p).
constexpr double kClosedFormWarning = 1e-9;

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
  const PolynomialN graded_V = graded(V);
  int changes = 0, first = -1, last = -1;
  for (int k = 0; k < o.rays; ++k) {
    const double theta = 2.0 * kPi * k / o.rays;
    const auto r = level_crossing(graded_V, k0, theta, o);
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
  std::string failure;  // why the check failed ("" when it passed)
};

// Why V fails the level check at k0 (its critical level is unverified or below k0); "" when it
// passes.
std::string level_failure(const CriticalLevelResult& c, double k0) {
  if (!c.c) return "level check failed: " + c.message;
  if (!c.verified) {
    const auto at = c.message.find("check failed: ");
    return "level check failed: " +
           (at == std::string::npos ? c.message : c.message.substr(at + 14));
  }
  if (*c.c < k0)
    return fmt::format(
        "level check failed: V̇ = 0 at ({:.4g}, {:.4g}) inside {{V ≤ k0}} (c* = {:.6g} < k0 = "
        "{:.6g})",
        c.x_star[0], c.x_star[1], *c.c, k0);
  return {};
}

// A result that is not finite is an error naming the quantity (an input whose scale overflows).
void require_finite(double value, const std::string& what) {
  if (!std::isfinite(value))
    throw Error(fmt::format("atrm: {} is not finite ({}); the inputs' scale overflows double", what,
                            value));
}

void require_finite(const AtrmResult& r) {
  require_finite(r.k0, "k0");
  if (r.start_level) require_finite(*r.start_level, "the start function's critical level");
  if (r.cct) require_finite(*r.cct, "the real CCT");
  for (const auto& x : r.expansions) {
    const std::string n = fmt::format("expansion N = {}: ", x.degree);
    for (const auto& t : dense2(x.V, "atrm").terms())
      require_finite(t.value, n + fmt::format("coefficient of x1^{} x2^{}", t.i, t.j));
    require_finite(x.t_s, n + "t_s");
    if (x.check.c) require_finite(*x.check.c, n + "critical level");
    for (const auto& [v, what] : {std::pair{x.area, "area"},
                                  {x.ecct, "ecct"},
                                  {x.error, "error"},
                                  {x.adaptive_area, "adaptive area"},
                                  {x.adaptive_ecct, "adaptive ecct"}})
      if (v) require_finite(*v, n + what);
  }
}

}  // namespace

double sound_start_k0(std::optional<double> start_level, const std::string& why,
                      std::optional<double> k0, std::optional<double> margin) {
  if (!start_level)
    throw Error("atrm: the start function's critical level did not pass the ray check (" + why +
                ")");
  const double k = k0 ? *k0 : margin.value_or(AtrmOptions::kDefaultMargin) * *start_level;
  if (k >= *start_level)
    throw Error(fmt::format(
        "atrm: k0 {} is at or above the start function's critical level {:.6g}; choose k0 "
        "below it",
        k, *start_level));
  return k;
}

TimeBracket first_failing_time(const AtrmTimeSearch& search, bool check_start,
                               const std::function<bool(double)>& passes) {
  double lo = 0, hi = -1;
  if (check_start && !passes(0.0)) {
    hi = 0;
  } else {
    for (double t = search.t_first; t <= search.t_max; t *= search.growth) {
      if (passes(t)) {
        lo = t;
      } else {
        hi = t;
        break;
      }
    }
  }
  if (hi < 0) return {lo, -1};
  while (hi - lo > search.t_tol) {
    const double mid = 0.5 * (lo + hi);
    (passes(mid) ? lo : hi) = mid;
  }
  return {lo, hi};
}

namespace {

// What every expansion of one atrm() run shares.
struct AtrmRun {
  const GflModel& model;
  const AtrmOptions& options;
  const std::vector<int>& degrees;  // options.degrees_for(model)
  VectorField f;                    // the true post-fault dynamics, shifted
  TaylorSystem system;
  Eigen::Matrix2d A;
  Polynomial2 V0;  // result.V0 in the kernel's layout
  AtrmResult result;
  int start_changes = 0;  // paper mode: sign changes of V̇ on {V_t = k0} at the very start
};

// V0 and k0: the sound start xᵀPx (AᵀP + PA = −I) with k0 below its verified critical level, or
// the caller's V0 and k0 (paper mode when V0 is not strictly Lyapunov near the origin).
void choose_start(AtrmRun& run) {
  const AtrmOptions& options = run.options;
  AtrmResult& result = run.result;
  Polynomial2& V0 = run.V0;
  if (options.v0) {
    V0 = Polynomial2(2);
    V0.at(2, 0) = (*options.v0)[0];
    V0.at(1, 1) = (*options.v0)[1];
    V0.at(0, 2) = (*options.v0)[2];
  } else {
    V0 = dense2(quadratic_lyapunov(run.A, Eigen::Matrix2d::Identity()), "atrm");
  }
  result.V0 = graded(V0);
  // Strict Lyapunov near the origin: −(AᵀP + PA) positive definite.
  const Eigen::Matrix2d P = gram(V0);
  const Eigen::Matrix2d Qdot = -(run.A.transpose() * P + P * run.A);
  if (!(Qdot(0, 0) > 0 && Qdot.determinant() > 0)) {
    result.k0 = *options.k0;
    return;
  }
  const CriticalLevelResult start = critical_level(graded(V0), run.f, options.box_final_level);
  result.start_level = start.c;
  result.start_sampled = start.c && start.verified;
  result.k0 = sound_start_k0(result.start_sampled ? start.c : std::nullopt, start.message,
                             options.k0, options.margin);
  result.sound_start = true;
}

// The start region {V0 ≤ k0} must lie in the level search's box, where every check looks, and
// reach past its resolution.
void require_start_in_box(const Polynomial2& V0, double k0, const CriticalLevelOptions& box) {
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

// The level check of V_t at k0: sound mode, a verified critical level ≥ k0; paper mode, no
// more sign changes of V̇_t along {V_t = k0} than at the start (`is_start` records those).
Visit check_level_of(AtrmRun& run, double t, Polynomial2 V, bool is_start) {
  const double k0 = run.result.k0;
  Visit v{t, false, std::nullopt, std::move(V), ""};
  if (run.result.sound_start) {
    const CriticalLevelResult c = critical_level(graded(v.V), run.f, run.options.box_search_level);
    if (c.c && c.verified && *c.c > 0) v.c = c.c;
    v.failure = level_failure(c, k0);
    v.pass = v.failure.empty();
    return v;
  }
  CriticalLevelOptions paper_rays = run.options.box_search_level;
  paper_rays.rays = 1440;
  const int changes = level_curve_sign_changes(v.V, run.f, k0, paper_rays);
  if (is_start) run.start_changes = changes;
  v.pass = changes >= 0 && changes <= run.start_changes;
  if (!v.pass)
    v.failure = changes < 0 ? "{V_t = k0} leaves the search box"
                            : fmt::format(
                                  "{{V_t = k0}} touches {{V̇_t = 0}} anew ({} sign changes of V̇_t "
                                  "along it, {} at the start)",
                                  changes, run.start_changes);
  return v;
}

using PolynomialOfTime = std::function<Polynomial2(double)>;

// t_s of one expansion (paper §IV.D): grow t geometrically while V_t passes the level check,
// then bisect the first failure to t_tol. The start of an expansion is the previous V (known
// to pass), except the very first, which is checked at t = 0.
void search_t_s(AtrmRun& run, AtrmExpansion& x, bool first, const PolynomialOfTime& V_at,
                std::vector<Visit>& visits) {
  const AtrmOptions& options = run.options;
  auto check = [&](double t) {
    visits.push_back(check_level_of(run, t, V_at(t), first && t == 0.0));
    ++x.level_evaluations;
    return visits.back().pass;
  };
  const TimeBracket bracket = first_failing_time(options, first, check);
  const double lo = bracket.t_used, hi = bracket.t_s;
  if (hi < 0) {
    x.t_s = x.t_used = lo;
    x.t_s_reason = fmt::format("V_t passed every check up to t = {:.4g} s", lo);
    return;
  }
  x.t_s_found = true;
  x.t_s = hi;
  x.t_used = lo;
  for (const auto& v : visits)
    if (v.t == hi) x.t_s_reason = fmt::format("at t = {:.5g} s: {}", hi, v.failure);
  if (x.closed_form_residual > kClosedFormWarning)
    x.t_s_reason += fmt::format(
        "; the closed form is inaccurate here (residual {:.2g} at t = 0: A is close to a "
        "repeated eigenvalue)",
        x.closed_form_residual);
}

// The expansion's region at t_used: V, the full level check at k0, area and eCCT.
void finish_expansion(const AtrmRun& run, AtrmExpansion& x, double t_used,
                      const PolynomialOfTime& V_at, const CriticalLevelOptions& check_level) {
  const AtrmOptions& options = run.options;
  const double k0 = run.result.k0;
  x.t_used = t_used;
  const Polynomial2 V = V_at(t_used);
  x.V = graded(V);
  const CriticalLevelResult check = critical_level(graded(V), run.f, check_level);
  x.check = {check.c, check.verified};
  x.reason = level_failure(check, k0);
  x.sampled = x.reason.empty();
  x.area = sublevel_area(graded(V), k0, check_level);
  const auto field = [&V](const Vec2& y) { return V.value(y[0], y[1]); };
  if (options.estimate_cct) {
    x.ecct =
        estimated_cct(gfl_scenario(run.model), EcctRegion::level_crossing(field, k0), options.ecct);
    const auto& cct = run.result.cct;
    if (x.ecct && cct) x.error = (*cct - *x.ecct) / *cct;
  }
}

// Adaptive level (sound mode): the largest {V_t < c*(t)} among the visited t, re-checked.
void adaptive_level(const AtrmRun& run, AtrmExpansion& x, const std::vector<Visit>& visits,
                    const CriticalLevelOptions& check_level) {
  const AtrmOptions& options = run.options;
  const Visit* best = nullptr;
  for (const auto& v : visits) {
    if (!v.c) continue;
    const double area = sublevel_area(graded(v.V), *v.c, options.box_search_level);
    if (!x.adaptive_area || area > *x.adaptive_area) {
      x.adaptive_area = area;
      best = &v;
    }
  }
  if (!best) return;
  const CriticalLevelResult c = critical_level(graded(best->V), run.f, check_level);
  x.adaptive_t = best->t;
  if (!(c.c && c.verified && *c.c > 0)) {
    x.adaptive_area.reset();
    return;
  }
  x.adaptive_sampled = true;
  x.adaptive_level = *c.c;
  x.adaptive_area = sublevel_area(graded(best->V), *c.c, check_level);
  if (options.estimate_cct) {
    const Polynomial2& W = best->V;
    x.adaptive_ecct = estimated_cct(
        gfl_scenario(run.model),
        EcctRegion::level_crossing([&W](const Vec2& y) { return W.value(y[0], y[1]); }, *c.c),
        options.ecct);
  }
}

// Expansion number e (degree run.degrees[e]) from V_start, eq. (17)-(20) in closed form.
AtrmExpansion expand(AtrmRun& run, size_t e, const Polynomial2& V_start) {
  const AtrmOptions& options = run.options;
  const Stopwatch clock;
  const int N = run.degrees[e];
  AtrmExpansion x;
  x.degree = N;
  x.level = run.result.k0;
  const AtrmMatrix B = atrm_matrix_exact(run.system, N);
  const AtrmLayout layout(2, N);
  const Eigen::VectorXd p0 = layout.pack(graded(V_start));  // eq. (17): padded with zeros
  const AtrmSolution sol(B, run.A, p0);
  x.closed_form_terms = sol.terms();
  x.closed_form_residual =
      (sol.coefficients(0.0) - p0).cwiseAbs().maxCoeff() / p0.cwiseAbs().maxCoeff();
  // V(·, t): at t = 0 the start itself (the closed form's value there carries its
  // cancellation error, which would make a "no growth" expansion worse than its start).
  const PolynomialOfTime V_at = [&](double t) {
    return dense2(t == 0.0 ? layout.unpack(p0) : sol.polynomial(t), "atrm");
  };
  std::vector<Visit> visits;
  search_t_s(run, x, e == 0, V_at, visits);
  // The last expansion gets the full check; earlier ones the search's (cheaper) one.
  const CriticalLevelOptions& check_level =
      e + 1 == run.degrees.size() ? options.box_final_level : options.box_search_level;
  finish_expansion(run, x, x.t_used, V_at, check_level);
  // Monotone guard: an expansion never ends worse than its start (t = 0 is the previous
  // expansion's V, padded), so a later region that fails the full check, or estimates a
  // shorter CCT (a smaller region when no CCT is estimated), falls back to t = 0.
  if (e > 0 && x.t_used > 0) {
    const AtrmExpansion& prev = run.result.expansions.back();
    const bool shrank =
        options.estimate_cct ? prev.ecct && (!x.ecct || *x.ecct < *prev.ecct) : x.area < prev.area;
    if ((prev.sampled && !x.sampled) || shrank) {
      finish_expansion(run, x, 0.0, V_at, check_level);
      x.fell_back = true;
    }
  }
  if (run.result.sound_start && options.adaptive) adaptive_level(run, x, visits, check_level);
  x.seconds = clock.seconds();
  return x;
}

// The best sampled expansion (largest eCCT, or area without eCCTs); an expansion that did not
// grow holds its start, the previous expansion's V, and is not counted twice.
std::optional<size_t> best_sampled(const AtrmResult& result, const AtrmOptions& options) {
  const auto score = [&](const AtrmExpansion& y) {
    return options.estimate_cct ? y.ecct.value_or(-1.0) : y.area.value_or(-1.0);
  };
  std::optional<size_t> best;
  for (size_t e = 0; e < result.expansions.size(); ++e) {
    const AtrmExpansion& x = result.expansions[e];
    const bool copy = e > 0 && x.t_used == 0 && result.expansions[e - 1].sampled;
    if (!x.sampled || copy) continue;
    if (!best || score(x) > score(result.expansions[*best])) best = e;
  }
  return best;
}

std::string run_message(const AtrmRun& run) {
  const AtrmResult& result = run.result;
  if (result.sound_start)
    return fmt::format("sound start V0 = xᵀPx (AᵀP + PA = −I), k0 = {:.6g}", result.k0);
  return fmt::format(
      "V0 is not a Lyapunov function (V̇0 quadratic part indefinite, V̇0 > 0 on {} "
      "arc(s) of {{V0 = k0}}); t_s read as the first t at which {{V_t = k0}} touches "
      "{{V̇_t = 0}} anew (more sign changes of V̇_t along the level curve than the {} "
      "at the start); {}",
      positive_vdot_arcs(run.V0, result.k0, run.f).size(), run.start_changes,
      result.sampled ? "a region passes the sampled level check"
                     : "no region passes the sampled level check");
}

// The interval prover on the reported expansion's region {V ≤ k0} (level k0, no search), and
// the verdicts that rest on it.
void certify_reported(const GflModel& model, AtrmResult& result) {
  const AtrmExpansion& shown = result.reported();
  CertifyOptions o;
  o.level = shown.level;
  o.search = false;
  o.estimate_cct = false;
  result.certificate = certify(gfl_scenario(model), shown.V, shown.level, o);
  result.certified = result.certificate->certified;
  result.conservative = result.certified && shown.ecct && result.cct && *shown.ecct <= *result.cct;
}

}  // namespace

AtrmResult atrm_2d(const GflModel& model, const AtrmOptions& options) {
  const StageModel& post = model.stage(Stage::kPostFault);
  const std::vector<int>& degrees = options.degrees_for(model);
  TaylorSystem system = taylor_gfl(post, model.sep_delta(), {std::max(1, degrees.back() - 1)});
  const Eigen::Matrix2d A = system.linear_part();
  AtrmRun run{model, options, degrees, post_fault_field(model), std::move(system), A, {}, {}};
  choose_start(run);
  require_start_in_box(run.V0, run.result.k0, options.box_search_level);
  std::optional<CctResult> real;
  if (options.estimate_cct) {
    real = real_cct(gfl_scenario(model), options.ecct.cct);
    run.result.cct = real->cct;
  }
  Polynomial2 V_start = run.V0;
  for (size_t e = 0; e < degrees.size(); ++e) {
    run.result.expansions.push_back(expand(run, e, V_start));
    V_start = dense2(run.result.expansions.back().V, "atrm");
  }
  AtrmResult& result = run.result;
  result.best = best_sampled(result, options);
  result.sampled = result.best.has_value();
  if (options.certify) certify_reported(model, result);
  if (real)
    result.ecct_message =
        compare_with_real_cct(result.reported().ecct, *real, below_level(result.k0), options.ecct)
            .message;
  result.message = run_message(run);
  require_finite(result);
  return result;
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
