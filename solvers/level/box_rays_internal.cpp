// The box-ray kernel of critical_level (2 states): rays r·(delta_max cos θ, omega_max sin θ)
// of a Polynomial2, the field in batches along each ray.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "lib/error.h"
#include "lib/units.h"
#include "solvers/level/critical_level_internal.h"

namespace lyapkit {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Candidate {
  double theta = 0, r = 0, value = kInf;
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
};

// The search rays of box_critical_level (internal::find_level's Search): ray k at angle
// 2πk/rays, refined over the angle (golden section) and then by NLopt.
class BoxRays {
 public:
  using Candidate = lyapkit::Candidate;
  using Violation = double;  // the angle of a check ray with V̇ ≥ 0 inside
  static constexpr bool kRunningCap = false;

  BoxRays(const Polynomial2& V, const VectorField& f, const CriticalLevelOptions& options)
      : V_(V), f_(f), o_(options), radii_(internal::radial_grid(options, 1.0)) {}

  // The ray at angle theta: its direction's cos and sin, and V along it (r in the units of
  // point()).
  struct Ray {
    double cos, sin;
    RayPolynomial2 V;
  };
  Ray ray(double theta) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {c, s, V_.along(o_.delta_max * c, o_.omega_max * s)};
  }
  Eigen::Vector2d point(const Ray& ray, double r) const {
    return {r * o_.delta_max * ray.cos, r * o_.omega_max * ray.sin};
  }
  double vdot(const Eigen::Vector2d& x) const { return V_.gradient(x[0], x[1]).dot(f_(x)); }
  double value(const Eigen::Vector2d& x) const { return V_.value(x[0], x[1]); }
  // V̇ at radius r of a ray.
  double vdot(const Ray& ray, double r) const {
    return ray.V.value_and_gradient(r).second.dot(f_(point(ray, r)));
  }
  // V and V̇ at radii_[k + i], i < n ≤ kRayBlock, of a ray: V by Horner across the radii, the
  // field in one batch.
  void samples(const Ray& ray, size_t k, int n, double* v, double* d) const {
    double x[2 * internal::kRayBlock], g1[internal::kRayBlock], g2[internal::kRayBlock],
        f[2 * internal::kRayBlock];
    const double* r = radii_.data() + k;
    ray.V.values_and_gradients(n, r, v, g1, g2);
    for (int i = 0; i < n; ++i) {
      x[i] = r[i] * o_.delta_max * ray.cos;
      x[n + i] = r[i] * o_.omega_max * ray.sin;
    }
    f_(2, n, x, f);
    for (int i = 0; i < n; ++i) d[i] = g1[i] * f[i] + g2[i] * f[n + i];
  }

  int count() const { return o_.rays; }
  int threads() const { return o_.threads; }
  Candidate search_ray(int k, double cap) const { return first_root(2.0 * kPi * k / o_.rays, cap); }

  // The largest level whose first crossing on the ray comes before the first root of V̇ (or
  // the first V ≤ 0): max of V on [r_min, r_end], r_end = that root (bisected). Empty
  // (value ∞) when V̇ < 0 and V > 0 on the whole ray. Once V exceeds `cap` the ray cannot
  // beat it: the march stops and the value returned is only a lower bound above cap.
  Candidate first_root(double theta, double cap = kInf) const {
    Candidate c;
    c.theta = theta;
    const Ray along = ray(theta);
    const internal::RayMarch march = internal::march_to_first_root(
        radii_, cap, [&](size_t k, int n, double* v, double* d) { samples(along, k, n, v, d); },
        [&](double r) { return vdot(along, r); }, [&](double r) { return along.V.value(r); });
    c.value = march.value;
    if (std::isfinite(march.value) && !march.capped) {
      c.r = march.r;
      c.x = point(along, march.r);
    }
    return c;
  }

  // A start is a local minimum over the ray index.
  bool is_start(const std::vector<Candidate>& rays, int k) const {
    const int n = o_.rays;
    const double here = rays[static_cast<size_t>(k)].value;
    return here <= rays[static_cast<size_t>((k + 1) % n)].value &&
           here <= rays[static_cast<size_t>((k + n - 1) % n)].value;
  }
  Candidate refine_start(const Candidate& ray) const {
    return refine(ray.theta, 2.0 * kPi / o_.rays, ray);
  }
  void polish(const std::vector<Candidate>&, const std::vector<int>&, Candidate&) const {}
  Candidate refine_violation(double theta) const {
    return refine(theta, 2.0 * kPi / o_.verify_rays, first_root(theta));
  }

  // c refined over the angles within half_width of theta, then by NLopt.
  Candidate refine(double theta, double half_width, Candidate c) const {
    c = refine_angle(theta - half_width, theta + half_width, c);
    const Candidate n = refine_nlopt(c);
    return n.value < c.value ? n : c;
  }

  // Golden-section minimisation of θ ↦ (candidate level on θ) on [a, b].
  Candidate refine_angle(double a, double b, Candidate best) const {
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    Candidate c1 = first_root(x1), c2 = first_root(x2);
    for (int it = 0; it < 40; ++it) {
      if (c1.value < best.value) best = c1;
      if (c2.value < best.value) best = c2;
      if (c1.value <= c2.value) {
        b = x2;
        x2 = x1;
        c2 = c1;
        x1 = b - g * (b - a);
        c1 = first_root(x1);
      } else {
        a = x1;
        x1 = x2;
        c1 = c2;
        x2 = a + g * (b - a);
        c2 = first_root(x2);
      }
    }
    if (c1.value < best.value) best = c1;
    if (c2.value < best.value) best = c2;
    return best;
  }

  // NLopt: min V s.t. V̇ = 0 in a small box around the candidate; the result is snapped back to
  // the first root on its own ray, so only a genuine first-root value can be returned.
  Candidate refine_nlopt(const Candidate& start) const {
    const double hx = 0.05 * o_.delta_max * std::max(start.r, 0.05);
    const double hy = 0.05 * o_.omega_max * std::max(start.r, 0.05);
    std::vector<double> x = {start.x[0], start.x[1]};
    const auto objective = [&](const double* p) { return value({p[0], p[1]}); };
    const auto constraint = [&](const double* p) { return vdot({p[0], p[1]}); };
    const std::vector<double> lower = {x[0] - hx, x[1] - hy}, upper = {x[0] + hx, x[1] + hy};
    internal::minimise(
        {objective, constraint, lower, upper, {0.1 * hx, 0.1 * hy}, 1e-12, 0, 0, 2000}, x);
    return first_root(std::atan2(x[1] / o_.omega_max, x[0] / o_.delta_max));
  }

  // Checks the origin's star-shaped part of {V < c} along rays: V reaches c before the search
  // radius, with V > 0 and V̇ < 0 before it (V̇ at the samples, V on the whole segment up to the
  // last sample below c). Between neighbouring rays whose crossings differ by more than
  // kThinJump, kThinRays more rays. Returns an empty string when it passes; on a V̇ ≥ 0 point
  // inside, *violation is set to its ray's angle (a missed, lower candidate).
  std::string verify(double c, std::optional<double>* violation) {
    *violation = std::nullopt;
    thin_rays_ = 0;
    const int n = o_.verify_rays;
    std::vector<double> angles(static_cast<size_t>(n)), reached;
    for (int k = 0; k < n; ++k) angles[static_cast<size_t>(k)] = 2.0 * kPi * (k + 0.5) / n;
    std::string problem = verify_rays(angles, c, violation, &reached);
    if (!problem.empty()) return problem;
    std::vector<double> thin;
    for (int k = 0; k < n; ++k) {
      const double a = reached[static_cast<size_t>(k)],
                   b = reached[static_cast<size_t>((k + 1) % n)];
      if (!(std::abs(a - b) > internal::kThinJump * std::min(a, b))) continue;
      for (int i = 1; i <= internal::kThinRays; ++i)
        thin.push_back(angles[static_cast<size_t>(k)] +
                       2.0 * kPi / n * i / (internal::kThinRays + 1));
    }
    thin_rays_ = static_cast<int>(thin.size());
    if (thin.empty()) return {};
    return verify_rays(thin, c, violation, &reached);
  }

  // verify() on the rays at `angles`: the first failing ray's problem (empty: all passed) and
  // *reached[k] the radius of the first sample with V ≥ c on ray k.
  std::string verify_rays(const std::vector<double>& angles, double c,
                          std::optional<double>* violation, std::vector<double>* reached) const {
    reached->assign(angles.size(), 1.0);
    const internal::RayFailure failure = internal::first_failing_ray(
        static_cast<int>(angles.size()), o_.threads, [&](int k, bool* vdot_violation) {
          const size_t i = static_cast<size_t>(k);
          return verify_ray(angles[i], c, vdot_violation, &(*reached)[i]);
        });
    if (failure.vdot_violation) *violation = angles[static_cast<size_t>(failure.ray)];
    return failure.problem;
  }

  // The check of verify() on the ray at angle theta; *vdot_violation is set when it fails with
  // V̇ ≥ 0 inside, *reached to the radius of the first sample with V ≥ c.
  std::string verify_ray(double theta, double c, bool* vdot_violation, double* reached) const {
    const Ray along = ray(theta);
    const internal::RayCheck check = internal::check_ray(
        radii_, internal::kRayBlock, c,
        [&](size_t k, int n, double* v, double* d) { samples(along, k, n, v, d); },
        [&] { return first_root(theta).value; });
    if (check.outcome == internal::RayOutcome::kPassed) *reached = radii_[check.k];
    return internal::ray_problem(
        check, along.V.coefficients(), radii_, c, [&](double r) { return point(along, r); },
        [&] { return fmt::format("θ = {:.6f} rad", theta); }, "box", vdot_violation);
  }

  std::string no_level() const {
    return fmt::format(
        "V̇ < 0 on all {} rays up to the search box (|δ−δs| ≤ {:g}, |ω| ≤ {:g}): no finite "
        "critical level there",
        o_.rays, o_.delta_max, o_.omega_max);
  }
  std::string searched() const { return fmt::format("{} rays", o_.rays); }
  std::string passed() const {
    return fmt::format(
        "sublevel set bounded with V > 0, V̇ < 0 on the check rays ({} more where the region is "
        "thin)",
        thin_rays_);
  }

 private:
  const Polynomial2& V_;
  const VectorField& f_;
  const CriticalLevelOptions& o_;
  std::vector<double> radii_;
  int thin_rays_ = 0;  // rays the last verify() added
};

// The first r where along(r) (V on one ray, r in the units of CriticalLevelOptions) reaches c,
// bisected; empty when V < c up to r = 1. The radii of radial_grid(), generated in place (this
// runs once per ray in hot loops).
template <class Along>
std::optional<double> first_crossing(const Along& along, double c,
                                     const CriticalLevelOptions& options) {
  double r_prev = 0;
  for (double r = options.r_min;;
       r = std::min(1.0, r + std::min(options.radial_growth * r, options.radial_resolution))) {
    if (along(r) >= c) {
      double lo = r_prev, hi = r;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (along(mid) >= c ? hi : lo) = mid;
      }
      return lo;
    }
    if (r >= 1.0) return std::nullopt;
    r_prev = r;
  }
}

// The closed polyline r_c(θ)·(delta_max cos θ, omega_max sin θ) on options.verify_rays rays,
// r_c = crossing(θ) or 1 (see sublevel_boundary).
template <class Crossing>
std::vector<Eigen::Vector2d> star_boundary(const CriticalLevelOptions& options,
                                           const Crossing& crossing) {
  const int n = options.verify_rays;
  std::vector<Eigen::Vector2d> points;
  points.reserve(static_cast<size_t>(n) + 1);
  for (int k = 0; k < n; ++k) {
    const double theta = 2.0 * kPi * (k + 0.5) / n;
    const double rc = crossing(theta).value_or(1.0);
    points.emplace_back(rc * options.delta_max * std::cos(theta),
                        rc * options.omega_max * std::sin(theta));
  }
  points.push_back(points.front());
  return points;
}

}  // namespace

namespace internal {

CriticalLevelResult box_critical_level(const Polynomial2& V, const VectorField& f,
                                       const CriticalLevelOptions& options) {
  BoxRays search(V, f, options);
  CriticalLevelResult result = find_level(search, options);
  if (!result.c) result.x_star = Eigen::Vector2d::Zero();
  return result;
}

std::optional<double> box_level_crossing(const Polynomial2& V, double c, double theta,
                                         const CriticalLevelOptions& options) {
  const RayPolynomial2 along =
      V.along(options.delta_max * std::cos(theta), options.omega_max * std::sin(theta));
  return first_crossing([&along](double r) { return along.value(r); }, c, options);
}

double box_sublevel_area(const Polynomial2& V, double c, const CriticalLevelOptions& options) {
  const int n = options.verify_rays;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double rc = box_level_crossing(V, c, 2.0 * kPi * (k + 0.5) / n, options).value_or(1.0);
    sum += rc * rc;
  }
  return 0.5 * options.delta_max * options.omega_max * sum * (2.0 * kPi / n);
}

std::vector<Eigen::Vector2d> box_sublevel_boundary(const Polynomial2& V, double c,
                                                   const CriticalLevelOptions& options) {
  return star_boundary(options,
                       [&](double theta) { return box_level_crossing(V, c, theta, options); });
}

std::vector<Eigen::Vector2d> box_sublevel_boundary(
    const std::function<double(const Eigen::Vector2d&)>& V, double c,
    const CriticalLevelOptions& options) {
  return star_boundary(options, [&](double theta) {
    const Eigen::Vector2d u(options.delta_max * std::cos(theta),
                            options.omega_max * std::sin(theta));
    return first_crossing([&](double r) { return V(r * u); }, c, options);
  });
}

}  // namespace internal
}  // namespace lyapkit
