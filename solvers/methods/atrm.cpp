#include "solvers/methods/atrm.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <cmath>

#include "lib/error.h"
#include "lib/lyapunov_region.h"
#include "lib/stopwatch.h"
#include "solvers/flow/ecct.h"
#include "solvers/methods/atrm_2d_internal.h"
#include "solvers/methods/zubov_lyapunov_n.h"
#include "symbolic/atrm.h"

namespace lyapkit {
namespace {

// What every expansion of one n-state run shares.
struct AtrmNRun {
  const ModelFile& model;
  const AtrmOptions& options;
  const std::vector<int>& degrees;  // options.degrees_for(model)
  VectorField f;                    // the true post-fault dynamics, shifted
  TaylorSystem system;
  Eigen::MatrixXd A;
  AtrmResult result;
};

// Why V fails the level check at k0; "" when it passes (a verified critical level ≥ k0).
std::string level_failure(const CriticalLevelResult& c, double k0) {
  if (!c.c) return "level check failed: " + c.message;
  if (!c.verified) return "level check failed: " + c.message;
  if (*c.c < k0)
    return fmt::format(
        "level check failed: V̇ = 0 at ({:.4g}) inside {{V ≤ k0}} (c* = {:.6g} < k0 = {:.6g})",
        fmt::join(c.x_star, ", "), *c.c, k0);
  return {};
}

// V0 and k0: the sound start xᵀPx (AᵀP + PA = −Q) with k0 below its verified critical level, or
// the caller's V0 and k0 (sound when its level is verified and above k0).
void choose_start(AtrmNRun& run) {
  const AtrmOptions& options = run.options;
  AtrmResult& result = run.result;
  const int n = static_cast<int>(run.A.rows());
  if (options.v0) {
    result.V0 = PolynomialN(n, 2);
    result.V0.part(2) = *options.v0;
  } else {
    result.V0 = quadratic_lyapunov(
        run.A, quadratic_form(n, options.start_q.empty() ? default_phi(n) : options.start_q));
  }
  const CriticalLevelResult start = critical_level(result.V0, run.f, options.final_level);
  if (start.c && start.verified) result.start_level = start.c;
  if (options.v0) {
    result.k0 = *options.k0;
    result.sound_start = result.start_level && result.k0 < *result.start_level;
    return;
  }
  result.k0 =
      internal::sound_start_k0(result.start_level, start.message, options.k0, options.margin);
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

using PolynomialOfTimeN = std::function<PolynomialN(double)>;

// The expansion's region at t_used: V, its level check at k0, and its eCCT.
void finish_expansion(const AtrmNRun& run, AtrmExpansion& x, double t_used,
                      const PolynomialOfTimeN& V_at, const CriticalLevelOptions& check_level) {
  const double k0 = run.result.k0;
  x.t_used = t_used;
  x.V = V_at(t_used);
  const CriticalLevelResult check = critical_level(x.V, run.f, check_level);
  x.check = {check.c, check.verified};
  x.reason = level_failure(check, k0);
  x.sampled = x.reason.empty();
  if (run.options.estimate_cct && run.model.scenario().has_fault())
    x.ecct = estimated_cct(run.model.scenario(),
                           sampled_ecct_region(run.model.scenario(), x.V, k0, check_level.radius),
                           run.options.ecct);
}

// Expansion number e (degree run.degrees[e]) from V_start, eq. (17)-(20) in closed form.
AtrmExpansion expand(AtrmNRun& run, size_t e, const PolynomialN& V_start) {
  const AtrmOptions& options = run.options;
  const Stopwatch clock;
  AtrmExpansion x;
  x.degree = run.degrees[e];
  x.level = run.result.k0;
  const AtrmMatrix B = atrm_matrix_exact(run.system, x.degree);
  const AtrmLayout layout(static_cast<int>(run.A.rows()), x.degree);
  const Eigen::VectorXd p0 = layout.pack(V_start);  // eq. (17): padded with zeros
  const AtrmSolution sol(B, run.A, p0);
  x.closed_form_terms = sol.terms();
  x.closed_form_residual =
      (sol.coefficients(0.0) - p0).cwiseAbs().maxCoeff() / p0.cwiseAbs().maxCoeff();
  // At t = 0 the start itself, not the closed form's value (which carries its rounding).
  const PolynomialOfTimeN V_at = [&](double t) {
    return t == 0.0 ? layout.unpack(p0) : sol.polynomial(t);
  };
  std::string failure_at_s;
  double failing_t = -1;
  const auto passes = [&](double t) {
    ++x.level_evaluations;
    const std::string why =
        level_failure(critical_level(V_at(t), run.f, options.search_level), run.result.k0);
    if (!why.empty() && (failing_t < 0 || t < failing_t)) {
      failing_t = t;
      failure_at_s = why;
    }
    return why.empty();
  };
  const internal::TimeBracket bracket = internal::first_failing_time(options, e == 0, passes);
  x.t_s_found = bracket.t_s >= 0;
  x.t_used = bracket.t_used;
  x.t_s = x.t_s_found ? bracket.t_s : bracket.t_used;
  x.t_s_reason = x.t_s_found ? fmt::format("at t = {:.5g} s: {}", x.t_s, failure_at_s)
                             : fmt::format("V_t passed every check up to t = {:.4g} s", x.t_used);
  const CriticalLevelOptions& check_level =
      e + 1 == run.degrees.size() ? options.final_level : options.search_level;
  finish_expansion(run, x, x.t_used, V_at, check_level);
  // Monotone guard, as in 2 states: a region that fails the full check after a sampled start,
  // or estimates a shorter CCT than the previous expansion, falls back to t = 0.
  if (e > 0 && x.t_used > 0) {
    const AtrmExpansion& prev = run.result.expansions.back();
    const bool shrank = prev.ecct && (!x.ecct || *x.ecct < *prev.ecct);
    if ((prev.sampled && !x.sampled) || shrank) {
      finish_expansion(run, x, 0.0, V_at, check_level);
      x.fell_back = true;
    }
  }
  x.seconds = clock.seconds();
  return x;
}

std::optional<size_t> best_sampled(const AtrmResult& result) {
  std::optional<size_t> best;
  for (size_t e = 0; e < result.expansions.size(); ++e) {
    const AtrmExpansion& x = result.expansions[e];
    const bool copy = e > 0 && x.t_used == 0 && result.expansions[e - 1].sampled;
    if (!x.sampled || copy) continue;
    if (!best || !x.ecct || x.ecct.value_or(-1.0) > result.expansions[*best].ecct.value_or(-1.0))
      best = e;
  }
  return best;
}

// What the reported expansion is worth: the interval prover's decision on its region {V ≤ k0}
// (certify_n at level k0, no search, kAtrmProofBoxes boxes; n ≤ kMaxCertifyStates), its eCCT
// against the real CCT (with a [fault] stage and a sampled expansion; from the certified region
// when certified), the share of the simulated reference domain its region covers.
void assess(const ModelFile& model, const AtrmOptions& options, AtrmResult& result) {
  const FaultScenario& scenario = model.scenario();
  const AtrmExpansion& shown = result.reported();
  if (options.certify && model.dimension() <= kMaxCertifyStates) {
    CertifyOptions o;
    o.level = result.k0;
    o.search = false;
    o.estimate_cct = false;
    o.max_boxes = kAtrmProofBoxes;
    result.certificate = certify(model.scenario(), shown.V, result.k0, o);
    result.certified = result.certificate->certified;
  }
  if (options.estimate_cct && result.sampled && scenario.has_fault()) {
    result.ecct =
        ecct(scenario,
             result.certified ? certified_ecct_region(scenario, shown.V, *result.certificate)
                              : sampled_ecct_region(scenario, shown.V, result.k0, kLevelRadius),
             options.ecct);
    result.conservative = result.certified && result.ecct->conservative;
  }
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

// ATRM of a model file with validated options.
AtrmResult atrm_file(const ModelFile& model, const AtrmOptions& options) {
  const FaultScenario& scenario = model.scenario();
  const std::vector<int>& degrees = options.degrees_for(model);
  TaylorSystem system = model.taylor({std::max(1, degrees.back() - 1)});
  const Eigen::MatrixXd A = system.linear_part();
  AtrmNRun run{model,
               options,
               degrees,
               shifted_field(scenario.stage(Stage::kPostFault), scenario.post_fault_equilibrium()),
               std::move(system),
               A,
               {}};
  choose_start(run);
  require_start_in_radius(run.result.k0, options.search_level);
  PolynomialN V_start = run.result.V0;
  for (size_t e = 0; e < degrees.size(); ++e) {
    run.result.expansions.push_back(expand(run, e, V_start));
    V_start = run.result.expansions.back().V;
  }
  AtrmResult& result = run.result;
  result.best = best_sampled(result);
  result.sampled = result.best.has_value();
  result.message =
      result.sound_start
          ? fmt::format("{}, k0 = {:.6g} below its verified level {:.6g}",
                        !options.v0 ? "sound start V0 = xᵀPx (AᵀP + PA = −Q)" : "V0 as given",
                        result.k0, *result.start_level)
          : fmt::format("V0 with k0 = {:.6g} is not a verified Lyapunov start ({}); {}", result.k0,
                        result.start_level ? "k0 at or above its level" : "its level is unverified",
                        result.sampled ? "a region passes the sampled level check"
                                       : "no region passes the sampled level check");
  for (const auto& x : result.expansions)
    for (const auto& t : x.V.terms())
      if (!std::isfinite(t.value))
        throw Error(
            fmt::format("atrm: expansion N = {}: the coefficient of x^({}) is not finite "
                        "({}); the inputs' scale overflows double",
                        x.degree, fmt::join(t.alpha, ","), t.value));
  assess(model, options, result);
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

CriticalLevelOptions AtrmOptions::cheap_box_level_options() {
  CriticalLevelOptions o;
  o.rays = 144;
  o.radial_resolution = 2.5e-3;
  o.refine_starts = 3;
  o.verify_rays = 288;
  return o;
}

CriticalLevelOptions AtrmOptions::cheap_level_options() {
  CriticalLevelOptions o = CriticalLevelOptions::metric_rays();
  o.directions = 600;
  o.verify_directions = 2400;
  o.refine_starts = 3;
  o.radial_resolution = 2.5e-3;
  return o;
}

const std::vector<int>& AtrmOptions::degrees_for(const AtrmModel& model) const {
  if (!degrees.empty()) return degrees;
  return std::holds_alternative<std::reference_wrapper<const GflModel>>(model) ? kBuiltinDegrees
                                                                               : kModelDegrees;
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
  box_search_level.validate(fmt::format("{}: box_search_level", where).c_str());
  box_final_level.validate(fmt::format("{}: box_final_level", where).c_str());
  for (const auto& [level, name] :
       {std::pair{&search_level, "search_level"}, {&final_level, "final_level"}})
    level->validate(fmt::format("{}: {}: critical_level", where, name).c_str());
  ecct.validate(fmt::format("{}: ecct", where).c_str());
  reference.validate(fmt::format("{}: reference", where).c_str());
}

const AtrmExpansion& AtrmResult::reported() const {
  LYAPKIT_ASSERT(!expansions.empty());
  return best ? expansions[*best] : expansions.back();
}

AtrmResult atrm(const AtrmModel& model, const AtrmOptions& options) {
  const auto* gfl = std::get_if<std::reference_wrapper<const GflModel>>(&model);
  const auto* file = std::get_if<std::reference_wrapper<const ModelFile>>(&model);
  check_start_forms(options, "atrm", gfl ? 2 : file->get().dimension(), gfl);  // first: its size
  options.validate("atrm");
  return gfl ? internal::atrm_2d(*gfl, options) : atrm_file(*file, options);
}

}  // namespace lyapkit
