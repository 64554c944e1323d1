// The two kernels of critical_level (box rays: box_rays_internal.cpp, metric rays:
// metric_rays_internal.cpp) and the ray march and closing check they share. Internal to
// solvers/.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "lib/lyapunov_region.h"
#include "lib/poly/polynomial.h"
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
CriticalLevelResult metric_critical_level(const PolynomialN& V, const VectorField& f,
                                          const CriticalLevelOptions& options);
double metric_sublevel_area(const PolynomialN& V, double c, const CriticalLevelOptions& options);

inline constexpr int kMaxRechecks = 10;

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

// Rays whose first crossings of c differ by more than this fraction of the smaller one have a
// thin part of the region between them (a sliver or a finger): the check adds kThinRays rays
// between them.
inline constexpr double kThinJump = 0.25;
inline constexpr int kThinRays = 16;

template <class Candidate>
struct CheckedLevel {
  Candidate best;
  std::string problem;  // why the check failed; empty when it passed
  int rechecks = 0;
};

// Checks the level best.value by verify(c, &violation), which returns the problem (empty when
// the sublevel set passes). A check direction that meets V̇ ≥ 0 inside {V < c} has exposed a
// thin sliver between the search directions: take refine(violation), and while that is lower
// than best, check again (at most kMaxRechecks times).
template <class Violation, class Candidate, class Verify, class Refine>
CheckedLevel<Candidate> check_level(Candidate best, const Verify& verify, const Refine& refine) {
  CheckedLevel<Candidate> out;
  for (;;) {
    std::optional<Violation> violation;
    out.problem = verify(best.value, &violation);
    if (out.problem.empty() || !violation || out.rechecks >= kMaxRechecks) break;
    const Candidate c = refine(*violation);
    if (!(c.value < best.value)) break;
    best = c;
    ++out.rechecks;
  }
  out.best = best;
  return out;
}

// Sets c, x_star, rechecks, verified (check passed and c > 0) and status of `result`.
template <class Result, class Candidate>
void set_verdict(Result& result, const CheckedLevel<Candidate>& checked) {
  result.c = checked.best.value;
  result.x_star = checked.best.x;
  result.rechecks = checked.rechecks;
  result.verified = checked.problem.empty() && checked.best.value > 0;
  result.status = result.verified ? CriticalLevelStatus::kOk : CriticalLevelStatus::kUnverified;
}

}  // namespace lyapkit::internal
