#include "solvers/methods/atrm.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>

#include "lib/error.h"
#include "lib/lyapunov_region.h"
#include "lib/poly/two_variable_internal.h"
#include "lib/stopwatch.h"
#include "solvers/flow/cct.h"
#include "solvers/flow/ecct.h"
#include "solvers/methods/atrm_2d_internal.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "symbolic/atrm.h"
#include "symbolic/dynamics.h"
#include "symbolic/model/expression_system.h"

namespace lyapkit {
namespace {

// The post-fault stage offers the swing form (System::swing_form): the 2-state kernel runs.
bool has_swing_form(const FaultScenario& scenario) {
  return scenario.stage(Stage::kPostFault).swing_form().has_value();
}

// Level options in the run's `geometry`; empty: that geometry's defaults.
CriticalLevelOptions in_geometry(std::optional<CriticalLevelOptions> o, LevelRays geometry) {
  if (!o)
    return geometry == LevelRays::kBox ? CriticalLevelOptions{}
                                       : CriticalLevelOptions::metric_rays();
  o->geometry = geometry;
  return *o;
}

// A closed-form residual above this (relative) is reported with t_s: the exponential sum
// cancels badly there (its terms are much larger than p).
constexpr double kClosedFormWarning = 1e-9;

// What every expansion of one run shares.
struct AtrmRun {
  const FaultScenario& scenario;
  const AtrmOptions& options;
  const std::vector<int>& degrees;  // options.degrees_for(model)
  // The swing form's kernel (atrm_2d_internal.h): rays in its box, the paper mode, areas, the
  // adaptive level, its real CCT. Otherwise directions in V0's metric.
  bool box;
  CriticalLevelOptions search_level, final_level;  // the options' in the run's geometry
  VectorField f;                                   // the true post-fault dynamics, shifted
  TaylorSystem system;
  Eigen::MatrixXd A;
  AtrmResult result;
  std::optional<CctResult> real;  // the built-in's real CCT by simulation (options.estimate_cct)
  int start_changes = 0;          // paper mode: sign changes of V̇ on {V_t = k0} at the very start

  // The built-in's start that is not strictly Lyapunov near the origin: t_s where
  // {V_t = k0} touches {V̇_t = 0} anew.
  bool paper_mode() const { return box && !result.sound_start; }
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
        "level check failed: V̇ = 0 at ({:.4g}) inside {{V ≤ k0}} (c* = {:.6g} < k0 = {:.6g})",
        fmt::join(c.x_star, ", "), *c.c, k0);
  return {};
}

// k0 of the sound default start (paper §IV.D, our default): `k0` when given, else margin ·
// start_level (kDefaultMargin without a margin). Throws Error("atrm: ...") when the start's level
// is not verified (`why` says why) or k0 is at or above it.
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

// V0 and k0: the sound start xᵀPx (AᵀP + PA = −Q; the built-in: Q = I) with k0 below its
// verified critical level, or the caller's V0 and k0. A model file's V0 is sound when its level
// is verified and above k0; the built-in's must be, unless it is not strictly Lyapunov near the
// origin (paper mode).
void choose_start(AtrmRun& run) {
  const AtrmOptions& options = run.options;
  AtrmResult& result = run.result;
  const int n = static_cast<int>(run.A.rows());
  if (options.v0) {
    result.V0 = Polynomial(n, 2);
    result.V0.part(2) = *options.v0;
  } else {
    result.V0 = quadratic_lyapunov(
        run.A, run.box
                   ? Eigen::MatrixXd::Identity(2, 2)
                   : quadratic_form(n, options.start_q.empty() ? default_phi(n) : options.start_q));
  }
  if (run.box && !internal::strictly_lyapunov(run.A, result.V0)) {
    result.k0 = *options.k0;
    return;
  }
  const CriticalLevelResult start = critical_level(result.V0, run.f, run.final_level);
  if (start.c && start.verified) result.start_level = start.c;
  if (options.v0 && !run.box) {
    result.k0 = *options.k0;
    result.sound_start = result.start_level && result.k0 < *result.start_level;
    return;
  }
  result.k0 = sound_start_k0(result.start_level, start.message, options.k0, options.margin);
  result.sound_start = true;
}

// The start region {V0 ≤ k0} is r ≤ sqrt(k0) in V0's metric: it must lie inside the level
// search's radius and reach past its resolution.
void require_start_in_radius(double k0, const CriticalLevelOptions& o) {
  const double r = std::sqrt(k0);
  if (!(r < o.radius))
    throw Error(fmt::format(
        "atrm: the start region {{V0 <= k0}} reaches sqrt(k0) = {:.4g}, beyond the level "
        "search's radius {:.4g}; lower k0",
        r, o.radius));
  if (!(r > o.r_min * o.radius))
    throw Error(fmt::format(
        "atrm: the start region {{V0 <= k0}} reaches only sqrt(k0) = {:.4g}, below the level "
        "search's resolution {:.4g}; raise k0",
        r, o.r_min * o.radius));
}

// The level check of V_t at k0: a verified critical level ≥ k0; paper mode, no more sign
// changes of V̇_t along {V_t = k0} than at the start (`is_start` records those).
internal::AtrmVisit check_level_of(AtrmRun& run, double t, Polynomial V, bool is_start) {
  const double k0 = run.result.k0;
  internal::AtrmVisit v{t, false, std::nullopt, std::move(V), ""};
  if (!run.paper_mode()) {
    const CriticalLevelResult c = critical_level(v.V, run.f, run.search_level);
    if (c.c && c.verified && *c.c > 0) v.c = c.c;
    v.failure = level_failure(c, k0);
    v.pass = v.failure.empty();
    return v;
  }
  CriticalLevelOptions paper_rays = run.search_level;
  paper_rays.rays = 1440;
  const int changes = internal::level_curve_sign_changes(v.V, run.f, k0, paper_rays);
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

// [t_used, t_s] of one expansion (paper §IV.D): steps t_first·growth^k while `passes`, then
// bisection of the first failure to t_tol. t = 0 is checked first only when `check_start` (its
// failure gives t_s = t_used = 0); t_s < 0 when every step up to t_max passed (t_used the last
// one).
struct TimeBracket {
  double t_used = 0, t_s = -1;
};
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

using PolynomialOfTime = std::function<Polynomial(double)>;

// t_s of one expansion. The start of an expansion is the previous V (known to pass), except the
// very first, which is checked at t = 0.
void search_t_s(AtrmRun& run, AtrmExpansion& x, bool first, const PolynomialOfTime& V_at,
                std::vector<internal::AtrmVisit>& visits) {
  auto check = [&](double t) {
    visits.push_back(check_level_of(run, t, V_at(t), first && t == 0.0));
    ++x.level_evaluations;
    return visits.back().pass;
  };
  const TimeBracket bracket = first_failing_time(run.options, first, check);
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

// The region whose exit ends the fault in the eCCT: the built-in's level crossing of V, a
// model file's sampled region.
EcctRegion region_of(const AtrmRun& run, const Polynomial& V, double level,
                     const CriticalLevelOptions& check_level) {
  return run.box ? internal::box_level_region(V, level)
                 : sampled_ecct_region(run.scenario, V, level, check_level.radius);
}

// The expansion's region at t_used: V, the full level check at k0, area (the built-in) and eCCT.
void finish_expansion(const AtrmRun& run, AtrmExpansion& x, double t_used,
                      const PolynomialOfTime& V_at, const CriticalLevelOptions& check_level) {
  const AtrmOptions& options = run.options;
  const double k0 = run.result.k0;
  x.t_used = t_used;
  x.V = V_at(t_used);
  const CriticalLevelResult check = critical_level(x.V, run.f, check_level);
  x.check = {check.c, check.verified};
  x.reason = level_failure(check, k0);
  x.sampled = x.reason.empty();
  if (run.box) x.area = sublevel_area(x.V, k0, check_level);
  if (options.estimate_cct && run.scenario.has_fault()) {
    x.ecct = estimated_cct(run.scenario, region_of(run, x.V, k0, check_level), options.ecct);
    const std::optional<double> cct = run.real ? run.real->cct : std::nullopt;
    if (x.ecct && cct) x.error = (*cct - *x.ecct) / *cct;
  }
}

// Expansion number e (degree run.degrees[e]) from V_start, eq. (17)-(20) in closed form.
AtrmExpansion expand(AtrmRun& run, size_t e, const Polynomial& V_start) {
  const AtrmOptions& options = run.options;
  const Stopwatch clock;
  AtrmExpansion x;
  x.degree = run.degrees[e];
  x.level = run.result.k0;
  const AtrmMatrix B = atrm_matrix_exact(run.system, x.degree);
  const AtrmLayout layout(static_cast<int>(run.A.rows()), x.degree);
  const Eigen::VectorXd p0 = layout.pack(V_start);  // eq. (17): padded with zeros
  const AtrmSolution sol(B, run.A, p0);
  x.closed_form_residual =
      (sol.coefficients(0.0) - p0).cwiseAbs().maxCoeff() / p0.cwiseAbs().maxCoeff();
  // V(·, t): at t = 0 the start itself (the closed form's value there carries its
  // cancellation error, which would make a "no growth" expansion worse than its start).
  const PolynomialOfTime V_at = [&](double t) {
    return t == 0.0 ? layout.unpack(p0) : sol.polynomial(t);
  };
  std::vector<internal::AtrmVisit> visits;
  search_t_s(run, x, e == 0, V_at, visits);
  // The last expansion gets the full check; earlier ones the search's (cheaper) one.
  const CriticalLevelOptions& check_level =
      e + 1 == run.degrees.size() ? run.final_level : run.search_level;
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
  if (run.box && run.result.sound_start && options.adaptive)
    internal::adaptive_level(run.scenario, options, run.f, x, visits, run.search_level,
                             check_level);
  x.seconds = clock.seconds();
  return x;
}

// The best sampled expansion: the largest eCCT (the built-in without eCCTs: the largest area; a
// model file: an expansion without eCCT replaces the ones before it); an expansion that did not
// grow holds its start, the previous expansion's V, and is not counted twice.
std::optional<size_t> best_sampled(const AtrmRun& run) {
  const auto ecct = [](const AtrmExpansion& y) { return y.ecct.value_or(-1.0); };
  const auto better = [&](const AtrmExpansion& x, const AtrmExpansion& best) {
    if (!run.box) return !x.ecct || ecct(x) > ecct(best);
    return run.options.estimate_cct ? ecct(x) > ecct(best)
                                    : x.area.value_or(-1.0) > best.area.value_or(-1.0);
  };
  const std::vector<AtrmExpansion>& expansions = run.result.expansions;
  std::optional<size_t> best;
  for (size_t e = 0; e < expansions.size(); ++e) {
    const AtrmExpansion& x = expansions[e];
    const bool copy = e > 0 && x.t_used == 0 && expansions[e - 1].sampled;
    if (!x.sampled || copy) continue;
    if (!best || better(x, expansions[*best])) best = e;
  }
  return best;
}

std::string run_message(const AtrmRun& run) {
  const AtrmResult& result = run.result;
  const char* sampled = result.sampled ? "a region passes the sampled level check"
                                       : "no region passes the sampled level check";
  if (run.box && result.sound_start)
    return fmt::format("sound start V0 = xᵀPx (AᵀP + PA = −I), k0 = {:.6g}", result.k0);
  if (run.box)
    return fmt::format(
        "V0 is not a Lyapunov function (V̇0 quadratic part indefinite, V̇0 > 0 on {} "
        "arc(s) of {{V0 = k0}}); t_s read as the first t at which {{V_t = k0}} touches "
        "{{V̇_t = 0}} anew (more sign changes of V̇_t along the level curve than the {} "
        "at the start); {}",
        internal::positive_vdot_arcs(dense2(result.V0, "atrm"), result.k0, run.f).size(),
        run.start_changes, sampled);
  if (result.sound_start)
    return fmt::format("{}, k0 = {:.6g} below its verified level {:.6g}",
                       !run.options.v0 ? "sound start V0 = xᵀPx (AᵀP + PA = −Q)" : "V0 as given",
                       result.k0, *result.start_level);
  return fmt::format("V0 with k0 = {:.6g} is not a verified Lyapunov start ({}); {}", result.k0,
                     result.start_level ? "k0 at or above its level" : "its level is unverified",
                     sampled);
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
  for (const auto& x : r.expansions) {
    const std::string n = fmt::format("expansion N = {}: ", x.degree);
    for (const auto& t : x.V.terms())
      require_finite(t.value,
                     n + fmt::format("the coefficient of x^({})", fmt::join(t.alpha, ",")));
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

// What the reported expansion is worth: the interval prover's decision on its region {V ≤ k0}
// (level k0, no search; a model file: n ≤ kMaxCertifyStates, kAtrmProofBoxes boxes), and the
// verdicts that rest on it: its eCCT against the real CCT (the swing form's kernel: the eCCT of its
// level crossing; a model file's: with a [fault] stage and a sampled expansion, from the certified
// region when certified), and a model file's share of the simulated reference domain its region
// covers.
void assess(const AtrmRun& run, AtrmResult& result) {
  const FaultScenario& scenario = run.scenario;
  const AtrmOptions& options = run.options;
  const AtrmExpansion& shown = result.reported();
  if (options.certify && scenario.dimension() <= kMaxCertifyStates) {
    CertifyOptions o;
    o.level = result.k0;
    o.search = false;
    o.estimate_cct = false;
    if (!run.box) o.max_boxes = kAtrmProofBoxes;
    result.certificate = certify(scenario, shown.V, result.k0, o);
    result.certified = result.certificate->certified;
  }
  if (run.real)
    result.ecct =
        compare_with_real_cct(shown.ecct, *run.real, below_level(result.k0), options.ecct);
  else if (!run.box && options.estimate_cct && result.sampled && scenario.has_fault())
    result.ecct =
        ecct(scenario,
             result.certified ? certified_ecct_region(scenario, shown.V, *result.certificate)
                              : sampled_ecct_region(scenario, shown.V, result.k0, kLevelRadius),
             options.ecct);
  result.conservative = result.certified && result.ecct && result.ecct->conservative;
  if (run.box) return;
  result.reference = sample_reference_domain(scenario.stage(Stage::kPostFault),
                                             scenario.post_fault_equilibrium(), options.reference);
  // Not wrapped: the reference counts a point settling on the SEP shifted by a period as not
  // settled (as assess_zubov).
  const LyapunovRegion region{shown.V,
                              result.k0,
                              scenario.post_fault_equilibrium(),
                              {},
                              level_domain(shown.V, kLevelRadius)};
  result.coverage = sample_coverage(result.reference,
                                    [&](const Eigen::VectorXd& x) { return region.contains(x); });
}

// ATRM with validated options on the post-fault SEP of `scenario`, its Taylor data `system`
// and the shifted field `f`.
AtrmResult run_atrm(const FaultScenario& scenario, bool box, VectorField f, TaylorSystem system,
                    const std::vector<int>& degrees, const AtrmOptions& options) {
  const Eigen::MatrixXd A = system.linear_part();
  const LevelRays geometry = box ? LevelRays::kBox : LevelRays::kMetric;
  AtrmRun run{scenario,
              options,
              degrees,
              box,
              in_geometry(options.search_level, geometry),
              in_geometry(options.final_level, geometry),
              std::move(f),
              std::move(system),
              A,
              {}};
  choose_start(run);
  if (box)
    internal::require_start_in_box(run.result.V0, run.result.k0, run.search_level);
  else
    require_start_in_radius(run.result.k0, run.search_level);
  if (box && options.estimate_cct) {
    run.real = real_cct(scenario, options.ecct.cct);
    if (run.real->cct) require_finite(*run.real->cct, "the real CCT");
  }
  Polynomial V_start = run.result.V0;
  for (size_t e = 0; e < degrees.size(); ++e) {
    run.result.expansions.push_back(expand(run, e, V_start));
    V_start = run.result.expansions.back().V;
  }
  AtrmResult& result = run.result;
  result.best = best_sampled(run);
  result.sampled = result.best.has_value();
  result.message = run_message(run);
  require_finite(result);
  assess(run, result);
  return std::move(run.result);
}

// The start forms of `options` as n(n+1)/2 finite numbers forming a positive definite form; the
// built-in's sound start has its own Q.
void check_start_forms(const AtrmOptions& options, const char* where, int n, bool builtin) {
  const auto require_form = [where, n](const std::vector<double>& q, const char* field) {
    const size_t size = static_cast<size_t>(n * (n + 1) / 2);
    if (q.size() != size)
      throw Error(fmt::format(
          "{}: {} takes the {} coefficients of x_i x_j (i <= j) of {} states, got {} numbers",
          where, field, size, n, q.size()));
    const Eigen::MatrixXd P = quadratic_form(n, q);
    if (!P.allFinite() || !std::isfinite(P.determinant()) ||
        Eigen::LLT<Eigen::MatrixXd>(P).info() != Eigen::Success || !(P.diagonal().minCoeff() > 0))
      throw Error(fmt::format("{}: {} must be a finite positive definite quadratic form, got {}",
                              where, field, fmt::join(q, ",")));
  };
  if (builtin && !options.start_q.empty())
    throw Error(fmt::format("{}: start_q is for a model file; the built-in's sound start has Q = I",
                            where));
  if (!options.start_q.empty()) require_form(options.start_q, "start_q");
  if (options.v0) require_form(*options.v0, "v0");
}

void validate_degrees(const std::vector<int>& degrees, const char* where) {
  int previous = kMinAtrmDegree;
  for (int n : degrees) {
    if (n < kMinAtrmDegree || n > kMaxAtrmDegree)
      throw Error(fmt::format("{}: degrees must be {}..{}, got {}", where, kMinAtrmDegree,
                              kMaxAtrmDegree, n));
    if (n < previous)
      throw Error(
          fmt::format("{}: degrees must not decrease, got {} after {}", where, n, previous));
    previous = n;
  }
}

}  // namespace
void AtrmTimeSearch::validate(const char* where) const {
  const auto require = [where](bool ok, const char* field, const char* rule, double got) {
    if (!ok) throw Error(fmt::format("{}: {} must be {}, got {:g}", where, field, rule, got));
  };
  require(std::isfinite(t_max) && t_max > 0 && t_max <= 100, "t_max", "in (0, 100] s", t_max);
  require(t_first >= 1e-6 && t_first < t_max, "t_first", "in [1e-6 s, t_max)", t_first);
  require(growth >= 1.01 && growth <= 100, "growth", "in [1.01, 100]", growth);
  require(t_tol >= 1e-9 && t_tol <= t_max, "t_tol", "in [1e-9 s, t_max]", t_tol);
}

CriticalLevelOptions AtrmOptions::cheap_level_options() {
  CriticalLevelOptions o;
  o.rays = 144;
  o.verify_rays = 288;
  o.directions = 600;
  o.verify_directions = 2400;
  o.refine_starts = 3;
  o.radial_resolution = 2.5e-3;
  return o;
}

const std::vector<int>& AtrmOptions::degrees_for(const FaultScenario& scenario) const {
  if (!degrees.empty()) return degrees;
  return has_swing_form(scenario) ? kBuiltinDegrees : kModelDegrees;
}

void AtrmOptions::validate(const char* where) const {
  validate_degrees(degrees, where);
  if (v0 && !k0) throw Error(fmt::format("{}: v0 needs k0 (the level of the start region)", where));
  if (k0 && !(std::isfinite(*k0) && *k0 > 0))
    throw Error(fmt::format("{}: k0 must be a finite number > 0, got {}", where, *k0));
  if (margin && !(*margin > 0 && *margin < 1))
    throw Error(fmt::format("{}: margin must be in (0, 1), got {}", where, *margin));
  if (margin && k0)
    throw Error(fmt::format(
        "{}: margin and k0 both given; margin sets k0 of the sound start, give one", where));
  AtrmTimeSearch::validate(where);
  for (const LevelRays geometry : {LevelRays::kBox, LevelRays::kMetric}) {
    in_geometry(search_level, geometry).validate(fmt::format("{}: search_level", where).c_str());
    in_geometry(final_level, geometry).validate(fmt::format("{}: final_level", where).c_str());
  }
  ecct.validate(fmt::format("{}: ecct", where).c_str());
  reference.validate(fmt::format("{}: reference", where).c_str());
}

const AtrmExpansion& AtrmResult::reported() const {
  LYAPKIT_ASSERT(!expansions.empty());
  return best ? expansions[*best] : expansions.back();
}

AtrmResult atrm(const FaultScenario& scenario, const AtrmOptions& options) {
  const bool box = has_swing_form(scenario);
  check_start_forms(options, "atrm", scenario.dimension(), box);  // first: its size
  options.validate("atrm");
  const std::vector<int>& degrees = options.degrees_for(scenario);
  const TaylorOptions order{std::max(1, degrees.back() - 1)};
  return run_atrm(scenario, box, post_fault_field(scenario), taylor_of(scenario, order, "atrm"),
                  degrees, options);
}

}  // namespace lyapkit
