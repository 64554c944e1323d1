// The two kernels of critical_level (box rays: box_rays_internal.cpp, metric rays:
// metric_rays_internal.cpp) and the ray march and closing check they share. Internal to
// solvers/.
#pragma once

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "lib/lyapunov_region.h"
#include "lib/parallel_internal.h"
#include "lib/poly/polynomial2_internal.h"
#include "solvers/level/critical_level.h"

namespace lyapkit::internal {

// The kernels behind critical_level.h's entry points, which validate the options and V first.
CriticalLevelResult box_critical_level(const Polynomial2& V, const VectorField& f,
                                       const CriticalLevelOptions& options);
std::optional<double> box_level_crossing(const Polynomial2& V, double c, double theta,
                                         const CriticalLevelOptions& options);
double box_sublevel_area(const Polynomial2& V, double c, const CriticalLevelOptions& options);
std::vector<Eigen::Vector2d> box_sublevel_boundary(const Polynomial2& V, double c,
                                                   const CriticalLevelOptions& options);
std::vector<Eigen::Vector2d> box_sublevel_boundary(
    const std::function<double(const Eigen::Vector2d&)>& V, double c,
    const CriticalLevelOptions& options);
CriticalLevelResult metric_critical_level(const Polynomial& V, const VectorField& f,
                                          const CriticalLevelOptions& options);
double metric_sublevel_area(const Polynomial& V, double c, const CriticalLevelOptions& options);

inline constexpr int kMaxRechecks = 10;
// The cap of a ray march that never stops early.
inline constexpr double kNoCap = std::numeric_limits<double>::infinity();

// One local NLopt search from x (updated in place) within [lower, upper], first step `step`:
// COBYLA for min objective(x) s.t. constraint(x) = 0 (to 1e-12), or Nelder-Mead without a
// constraint; stops at xtol_rel, xtol_abs or ftol_rel (0: not used) or after max_evaluations.
// A roundoff-limited stop keeps the best x found; every other failure (an exception of the
// objective included) throws Error("critical_level: NLopt failed: ...").
struct LocalSearch {
  std::function<double(const double*)> objective, constraint;
  std::vector<double> lower, upper, step;
  double xtol_rel = 0, xtol_abs = 0, ftol_rel = 0;
  int max_evaluations = 0;
};
void minimise(const LocalSearch& search, std::vector<double>& x);

// The sample radii of every ray: r ∈ [r_min, 1] in steps min(radial_growth·r,
// radial_resolution) (see CriticalLevelOptions), times `scale`.
inline std::vector<double> radial_grid(const CriticalLevelOptions& o, double scale) {
  std::vector<double> radii;
  for (double r = o.r_min; r < 1.0; r += std::min(o.radial_growth * r, o.radial_resolution))
    radii.push_back(r * scale);
  radii.push_back(scale);
  return radii;
}

// Where a ray's first root of V̇ (or first V ≤ 0) caps the level: the max of V before it and
// the radius of that max. value ∞ (r = 0) when V̇ < 0 and V > 0 on the whole ray or a sample is
// not finite; capped (value = that V, r = 0) when the march stopped once V exceeded the cap.
struct RayMarch {
  double r = 0, value = std::numeric_limits<double>::infinity();
  bool capped = false;
};

// Samples of a ray are taken in blocks of at most kRayBlock radii: samples(k, n, v, d) sets
// v[i] = V and d[i] = V̇ at radii[k + i] for i < n, so a block vectorises across radii.
inline constexpr int kRayBlock = 16;

// Marches r over `radii` with `samples` until V̇ ≥ 0 or V ≤ 0, then bisects that root (80
// halvings at most, to 1e-14 relative) with vdot(r) = V̇ and value(r) = V.
template <class Samples, class Vdot, class Value>
RayMarch march_to_first_root(const std::vector<double>& radii, double cap, const Samples& samples,
                             const Vdot& vdot, const Value& value) {
  double r_prev = radii.front(), vmax = -std::numeric_limits<double>::infinity(), r_at_max = r_prev;
  double vs[kRayBlock], ds[kRayBlock];
  for (size_t k0 = 0; k0 < radii.size(); k0 += kRayBlock) {
    const int n = static_cast<int>(std::min<size_t>(kRayBlock, radii.size() - k0));
    samples(k0, n, vs, ds);
    for (int i = 0; i < n; ++i) {
      const size_t k = k0 + static_cast<size_t>(i);
      const double r = radii[k], v = vs[i], d = ds[i];
      if (!std::isfinite(d) || !std::isfinite(v)) return {};
      if (d >= 0 || v <= 0) {
        double lo = k == 0 ? r : r_prev, hi = r;
        for (int it = 0; it < 80 && hi - lo > 1e-14 * hi; ++it) {
          const double mid = 0.5 * (lo + hi);
          (vdot(mid) >= 0 || value(mid) <= 0 ? hi : lo) = mid;
        }
        const double v_end = value(lo);
        if (v_end > vmax) {
          vmax = v_end;
          r_at_max = lo;
        }
        return {r_at_max, vmax, false};
      }
      if (v > vmax) {
        vmax = v;
        r_at_max = r;
      }
      if (v > cap) return {0.0, v, true};
      r_prev = r;
    }
  }
  return {};
}

// `samples` for march_to_first_root from sample(r) = {V, V̇}, one radius at a time.
template <class Sample>
auto pointwise_samples(const std::vector<double>& radii, const Sample& sample) {
  return [&radii, &sample](size_t k, int n, double* v, double* d) {
    for (int i = 0; i < n; ++i) std::tie(v[i], d[i]) = sample(radii[k + static_cast<size_t>(i)]);
  };
}

// The segment of a check ray r·w, r ∈ [0, r_end], from V(r w) = Σ coefficients[m] r^m:
// segment_verdict of V(s·r_end·w), i.e. V ≤ c and V > 0 on the whole segment, not only at the
// ray's samples (lib/lyapunov_region.h).
inline SegmentVerdict ray_segment(const std::vector<double>& coefficients, double r_end, double c) {
  std::vector<double> v(coefficients);
  double power = 1;
  for (double& x : v) {
    x *= power;
    power *= r_end;
  }
  return segment_verdict(v, c);
}

// Where the check of a ray failed on the whole segment below its last sample under c: empty
// when it passed (kInside, or kAboveLevel: V reaches c between samples before that sample, so
// the ray's region ends earlier and its samples checked more than needed).
inline std::string segment_problem(SegmentVerdict verdict) {
  switch (verdict) {
    case SegmentVerdict::kNotPositive:
      return "V <= 0 between the samples inside {V < c}";
    case SegmentVerdict::kUndecided:
      return "V < c and V > 0 not decided between the samples (segment budget)";
    default:
      return {};
  }
}

// What the check of one ray met first, at sample k: V ≥ c (passed), V ≤ 0, or V̇ ≥ 0 (value v)
// inside {V < c}; or no sample with V ≥ c (k = the number of radii).
enum class RayOutcome { kPassed, kNotPositive, kVdotViolation, kUnbounded };
struct RayCheck {
  RayOutcome outcome = RayOutcome::kUnbounded;
  size_t k = 0;
  double v = 0;
};

// The check of a ray at the level c on `radii`, sampled as in march_to_first_root in blocks of
// `block` (≤ kRayBlock): V > 0 and V̇ < 0 at the samples until V ≥ c. At a sample with V̇ ≥ 0, V
// may touch c between samples at the V̇ root itself (the tangency): root_level() (the ray's
// bisected first-root level) decides, not the sample past it. Then ray_problem() checks V on
// the whole segment below the last sample under c.
template <class Samples, class RootLevel>
RayCheck check_ray(const std::vector<double>& radii, int block, double c, const Samples& samples,
                   const RootLevel& root_level) {
  const double rel = 1e-9 * std::max(1.0, std::abs(c));
  double vs[kRayBlock], ds[kRayBlock];
  for (size_t k0 = 0; k0 < radii.size(); k0 += static_cast<size_t>(block)) {
    const int m = static_cast<int>(std::min<size_t>(static_cast<size_t>(block), radii.size() - k0));
    samples(k0, m, vs, ds);
    for (int i = 0; i < m; ++i) {
      const size_t k = k0 + static_cast<size_t>(i);
      if (vs[i] >= c - rel) return {RayOutcome::kPassed, k, vs[i]};
      if (!(vs[i] > 0)) return {RayOutcome::kNotPositive, k, vs[i]};
      if (ds[i] >= 0)
        return {root_level() >= c - rel ? RayOutcome::kPassed : RayOutcome::kVdotViolation, k,
                vs[i]};
    }
  }
  return {RayOutcome::kUnbounded, radii.size(), 0};
}

// The problem of a check ray from its check at the level c (empty: passed): `coefficients` V
// along the ray, point(r) its point at radius r, along() the ray's name for the message and
// `bound` what limits the search ("box", "radius"). *vdot_violation is set on V̇ ≥ 0 inside.
template <class Point, class Along>
std::string ray_problem(const RayCheck& check, const std::vector<double>& coefficients,
                        const std::vector<double>& radii, double c, const Point& point,
                        const Along& along, const char* bound, bool* vdot_violation) {
  switch (check.outcome) {
    case RayOutcome::kPassed: {  // V on the whole segment below the last sample under c
      const std::string problem =
          check.k == 0 ? std::string()
                       : segment_problem(ray_segment(coefficients, radii[check.k - 1], c));
      return problem.empty() ? problem : fmt::format("{} along {}", problem, along());
    }
    case RayOutcome::kNotPositive:
      return fmt::format("V ≤ 0 inside {{V < c}} at ({:.6g})",
                         fmt::join(point(radii[check.k]), ", "));
    case RayOutcome::kVdotViolation:
      *vdot_violation = true;
      return fmt::format("V̇ ≥ 0 inside {{V < c}} at ({:.6g}), V = {:.6g}",
                         fmt::join(point(radii[check.k]), ", "), check.v);
    default:
      return fmt::format("{{V < c}} is not bounded within the search {} along {}", bound, along());
  }
}

// The first of n check rays that fails: check(k, &vdot_violation) is ray k's problem (empty:
// passed). The rays are shared out among `threads`; the failure reported is that of the first
// failing ray, as in a pass in order (ray = n: every ray passed).
struct RayFailure {
  int ray = 0;
  std::string problem;
  bool vdot_violation = false;
};
template <class Check>
RayFailure first_failing_ray(int n, int threads, const Check& check) {
  std::vector<RayFailure> failures(static_cast<size_t>(n));
  std::atomic<int> first{n};
  parallel_for(n, threads, [&](int k) {
    if (k > first) return;  // a ray before k already failed
    RayFailure& failure = failures[static_cast<size_t>(k)];
    failure.problem = check(k, &failure.vdot_violation);
    if (failure.problem.empty()) return;
    int seen = first;
    while (k < seen && !first.compare_exchange_weak(seen, k)) {
    }
  });
  if (first == n) return {n, {}, false};
  RayFailure out = std::move(failures[static_cast<size_t>(first.load())]);
  out.ray = first;
  return out;
}

// Rays whose first crossings of c differ by more than this fraction of the smaller one have a
// thin part of the region between them (a sliver or a finger): the check adds kThinRays rays
// between them.
inline constexpr double kThinJump = 0.25;
inline constexpr int kThinRays = 16;

// The search of critical_level on the rays of `search` (the kernels' BoxRays, MetricRays):
// - every search ray's first root (search_ray(k, cap)), a coarse pass (every 8th ray) first
//   whose minimum caps the others' march (Search::kRunningCap: the cap also lowers as the rays
//   finish, on one thread);
// - the best rays that is_start(rays, k) picks refined (refine_start), then polish();
// - the level checked (verify, refine_violation: below), the message naming searched() and
//   passed(); no_level() is the message without a level.
// The rays, the refinements and the check rays are shared out among search.threads().
template <class Search>
CriticalLevelResult find_level(Search& search, const CriticalLevelOptions& options) {
  using Candidate = typename Search::Candidate;
  const int n = search.count(), coarse = (n + 7) / 8;
  std::vector<Candidate> rays(static_cast<size_t>(n));
  parallel_for(coarse, search.threads(),
               [&](int i) { rays[static_cast<size_t>(8 * i)] = search.search_ray(8 * i, kNoCap); });
  double cap = kNoCap;
  for (int i = 0; i < coarse; ++i) cap = std::min(cap, rays[static_cast<size_t>(8 * i)].value);
  parallel_for(n - coarse, search.threads(), [&](int i) {
    const int k = i / 7 * 8 + i % 7 + 1;  // the i-th ray not in the coarse pass
    rays[static_cast<size_t>(k)] = search.search_ray(k, cap);
    if (Search::kRunningCap) cap = std::min(cap, rays[static_cast<size_t>(k)].value);
  });

  CriticalLevelResult result;
  std::vector<int> order(rays.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return rays[static_cast<size_t>(a)].value < rays[static_cast<size_t>(b)].value;
  });
  const Candidate& first = rays[static_cast<size_t>(order[0])];
  if (!std::isfinite(first.value)) {
    result.message = search.no_level();
    return result;
  }
  const double ray_best = first.value;
  std::vector<int> starts;  // best first
  for (int k : order) {
    if (static_cast<int>(starts.size()) >= options.refine_starts ||
        !std::isfinite(rays[static_cast<size_t>(k)].value))
      break;
    if (search.is_start(rays, k)) starts.push_back(k);
  }
  std::vector<Candidate> refined(starts.size());
  parallel_for(static_cast<int>(starts.size()), search.threads(), [&](int i) {
    refined[static_cast<size_t>(i)] =
        search.refine_start(rays[static_cast<size_t>(starts[static_cast<size_t>(i)])]);
  });
  Candidate best = first;
  for (const Candidate& c : refined)
    if (c.value < best.value) best = c;
  search.polish(rays, order, best);

  // A check ray that meets V̇ ≥ 0 inside {V < c} has exposed a thin sliver between the search
  // rays: take refine_violation(it), and while that is lower than best, check again (at most
  // kMaxRechecks times).
  std::string problem;  // why the check failed; empty when it passed
  int rechecks = 0;
  for (;;) {
    std::optional<typename Search::Violation> violation;
    problem = search.verify(best.value, &violation);
    if (problem.empty() || !violation || rechecks >= kMaxRechecks) break;
    const Candidate c = search.refine_violation(*violation);
    if (!(c.value < best.value)) break;
    best = c;
    ++rechecks;
  }
  // verified: the check passed and c > 0.
  result.c = best.value;
  result.x_star = best.x;
  result.verified = problem.empty() && best.value > 0;
  result.status = result.verified ? CriticalLevelStatus::kOk : CriticalLevelStatus::kUnverified;
  result.message = fmt::format(
      "min of V on V̇=0 (first root on rays) at ({:.6g}); {}, best ray {:.8g}, refined {:.8g}, {} "
      "re-check(s); {}",
      fmt::join(best.x, ", "), search.searched(), ray_best, best.value, rechecks,
      result.verified ? search.passed() : (best.value > 0 ? "check failed: " + problem : "c ≤ 0"));
  return result;
}

}  // namespace lyapkit::internal
