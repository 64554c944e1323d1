// The metric-ray kernel of critical_level (any n): rays x = r·T u in the metric of V's
// quadratic part, on quasi-uniform directions of the sphere.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/special_functions/erf.hpp>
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
constexpr int kMaxRefineEvaluations = 400;
constexpr int kMaxCriticalPointEvaluations = 1000;
// The constrained refinement replaces a level only when it lowers it by more than this
// fraction: below it the gain is the optimiser's noise (it sees the field's last bits, which
// may differ between runs with the memory alignment of the vectorised field), and the level
// stays the ray search's, bit for bit.
constexpr double kSignificantDrop = 1e-12;
constexpr double kDistinctSpacings = 4.0;

struct Candidate {
  Eigen::VectorXd u;  // direction on the unit sphere
  double r = 0, value = kInf;
  Eigen::VectorXd x;    // the point of the level (empty when capped)
  bool capped = false;  // the march stopped above the cap: value is only a lower bound
};

bool significantly_lower(const Candidate& a, const Candidate& b) {
  return a.value < b.value - kSignificantDrop * std::abs(b.value);
}

// T with xᵀ P x = |u|² for x = T u, P the symmetric matrix of V's quadratic part.
Eigen::MatrixXd metric_map(const Polynomial& V, const char* where) {
  const int n = V.dimension();
  const Eigen::MatrixXd p = quadratic_form(n, V.part(2));
  const Eigen::LLT<Eigen::MatrixXd> llt(p);
  if (!p.allFinite() || llt.info() != Eigen::Success)
    throw Error(fmt::format("{}: V's quadratic part must be positive definite", where));
  // P = L Lᵀ, T = L⁻ᵀ.
  return llt.matrixU().solve(Eigen::MatrixXd::Identity(n, n));
}

// The search rays of metric_critical_level (internal::find_level's Search): `directions`
// quasi-uniform directions u, rays x = r·T u, refined over the direction and then as a
// constrained minimum of V on V̇ = 0; one thread.
class MetricRays {
 public:
  using Candidate = lyapkit::Candidate;
  using Violation = Eigen::VectorXd;  // the direction of a check ray with V̇ ≥ 0 inside
  static constexpr bool kRunningCap = true;

  MetricRays(const Polynomial& V, const VectorField& f, const CriticalLevelOptions& o)
      : V_(V),
        f_(f),
        o_(o),
        t_(metric_map(V, "critical_level")),
        radii_(internal::radial_grid(o, o.radius)),
        directions_(sphere_directions(V.dimension(), o.directions, 0.0)),
        check_(sphere_directions(V.dimension(), o.verify_directions, 0.5)),
        spacing_(search_spacing(V.dimension(), o.directions)) {}

  // Angular spacing of `count` directions: (area of the unit sphere / count)^(1/(n−1)).
  static double search_spacing(int n, int count) {
    const double area = 2.0 * std::pow(kPi, 0.5 * n) / std::tgamma(0.5 * n);
    return std::pow(area / count, 1.0 / (n - 1));
  }

  Eigen::VectorXd point(const Eigen::VectorXd& u, double r) const { return r * (t_ * u); }
  double vdot(const Eigen::VectorXd& x) const { return V_.gradient(x).dot(f_(x)); }
  // V̇ at radius r of the ray r·w along which V is `ray`.
  double vdot(const RayPolynomial& ray, const Eigen::VectorXd& w, double r) const {
    return ray.value_and_gradient(r).second.dot(f_(r * w));
  }
  // x = T z.
  Eigen::VectorXd from_metric(const double* z, int n) const {
    return t_ * Eigen::Map<const Eigen::VectorXd>(z, n);
  }

  // The largest level whose first crossing on the ray comes before the first root of V̇ (or
  // the first V ≤ 0), bisected; value ∞ when V̇ < 0 and V > 0 on the whole ray. Stops once V
  // exceeds `cap` (the value is then only a lower bound above cap).
  Candidate first_root(const Eigen::VectorXd& u, double cap = kInf) const {
    Candidate c{u, 0.0, kInf, {}};
    const Eigen::VectorXd w = t_ * u;
    const RayPolynomial ray = V_.along(w);
    const auto vdot_at = [&](double r) { return vdot(ray, w, r); };
    const auto value = [&](double r) { return ray.value(r); };
    const auto sample = [&](double r) { return std::pair{value(r), vdot_at(r)}; };
    const internal::RayMarch march = internal::march_to_first_root(
        radii_, cap, internal::pointwise_samples(radii_, sample), vdot_at, value);
    c.value = march.value;
    c.capped = march.capped;
    if (std::isfinite(march.value) && !march.capped) {
      c.r = march.r;
      c.x = march.r * w;
    }
    return c;
  }

  // NLopt (Nelder-Mead) over the direction: min of the first-root level on rays
  // u(t) = normalize(u0 + Σ t_i e_i), e_i an orthonormal basis of the tangent space at u0 and
  // |t_i| ≤ the search spacing. Every value it sees is a genuine first-root level.
  Candidate refine(const Candidate& start, double spacing) const {
    if (start.capped || !std::isfinite(start.value)) return start;
    const int n = static_cast<int>(start.u.size());
    // Householder-free tangent basis: the last n − 1 columns of a QR of u0.
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Eigen::MatrixXd(start.u));
    const Eigen::MatrixXd basis = Eigen::MatrixXd(qr.householderQ()).rightCols(n - 1);
    Candidate best = start;
    const auto objective = [&](const double* t) {
      const Eigen::VectorXd u =
          (start.u + basis * Eigen::Map<const Eigen::VectorXd>(t, n - 1)).normalized();
      const Candidate c = first_root(u);
      if (c.value < best.value) best = c;
      return std::isfinite(c.value) ? c.value : HUGE_VAL;
    };
    std::vector<double> t(static_cast<size_t>(n - 1), 0.0);
    internal::minimise({objective,
                        {},
                        std::vector<double>(t.size(), -spacing),
                        std::vector<double>(t.size(), spacing),
                        std::vector<double>(t.size(), 0.25 * spacing),
                        0,
                        1e-10,
                        1e-13,
                        kMaxRefineEvaluations},
                       t);
    return best;  // the best first root seen
  }

  // NLopt (COBYLA): min V(T z) s.t. V̇(T z) = 0 for z within 10% of |z0| of the candidate's
  // z0 = T⁻¹x (the metric's coordinates), then snapped back to the first root on the ray
  // through the result, so only a genuine first-root value is returned (as in 2 states).
  Candidate refine_critical_point(const Candidate& start) const {
    if (start.capped || !std::isfinite(start.value) || start.x.size() == 0) return start;
    const int n = static_cast<int>(start.u.size());
    const Eigen::VectorXd z0 = start.r * start.u;
    const double h = 0.1 * z0.norm();
    std::vector<double> z(z0.data(), z0.data() + n), lo(z), hi(z);
    for (int i = 0; i < n; ++i) {
      lo[static_cast<size_t>(i)] = z0[i] - h;
      hi[static_cast<size_t>(i)] = z0[i] + h;
    }
    internal::minimise(
        {[&](const double* p) { return V_.value(from_metric(p, n)); },
         [&](const double* p) { return vdot(from_metric(p, n)); }, lo, hi,
         std::vector<double>(z.size(), 0.1 * h), 1e-12, 0, 0, kMaxCriticalPointEvaluations},
        z);
    const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(z.data(), n).normalized();
    if (!u.allFinite()) return start;
    const Candidate c = first_root(u);
    return significantly_lower(c, start) ? c : start;
  }

  int count() const { return o_.directions; }
  int threads() const { return 1; }
  Candidate search_ray(int k, double cap) const {
    return first_root(directions_[static_cast<size_t>(k)], cap);
  }
  // The best rays are the starts; each is refined over the direction.
  bool is_start(const std::vector<Candidate>&, int) const { return true; }
  Candidate refine_start(const Candidate& ray) const { return refine(ray, spacing_); }
  // The best refined as a constrained minimum, and the constrained search from the best ray of
  // up to refine_starts others (the best rays often share one basin), each more than
  // kDistinctSpacings search spacings from every start before it (a critical point between the
  // search rays, below the rays' levels).
  void polish(const std::vector<Candidate>& rays, const std::vector<int>& order,
              Candidate& best) const {
    if (const Candidate c = refine_critical_point(best); significantly_lower(c, best)) best = c;
    std::vector<const Candidate*> distinct;
    for (int k : order) {
      const Candidate& ray = rays[static_cast<size_t>(k)];
      if (static_cast<int>(distinct.size()) >= o_.refine_starts || !std::isfinite(ray.value)) break;
      bool far = true;
      for (const Candidate* s : distinct)
        far =
            far && std::acos(std::clamp(ray.u.dot(s->u), -1.0, 1.0)) > kDistinctSpacings * spacing_;
      if (!far) continue;
      distinct.push_back(&ray);
      const Candidate c = refine_critical_point(ray);
      if (significantly_lower(c, best)) best = c;
    }
  }
  // A violation's direction refined over the direction, then as a constrained minimum.
  Candidate refine_violation(const Eigen::VectorXd& u) const {
    const Candidate directed = refine(first_root(u), spacing_);
    const Candidate constrained = refine_critical_point(directed);
    return significantly_lower(constrained, directed) ? constrained : directed;
  }

  // The star-shaped part of {V < c} on the check directions: V reaches c within the radius,
  // with V̇ < 0 at the samples before it and V > 0 on the whole segment (segment_verdict). Empty
  // string when it passes; on V̇ ≥ 0 inside, *violation is that direction (a lower candidate
  // between the search rays).
  std::string verify(double c, std::optional<Eigen::VectorXd>* violation) const {
    *violation = std::nullopt;
    const internal::RayFailure failure = internal::first_failing_ray(
        static_cast<int>(check_.size()), 1, [&](int k, bool* vdot_violation) {
          const Eigen::VectorXd& u = check_[static_cast<size_t>(k)];
          const Eigen::VectorXd w = t_ * u;
          const RayPolynomial ray = V_.along(w);
          const auto sample = [&](double r) { return std::pair{ray.value(r), vdot(ray, w, r)}; };
          const internal::RayCheck check =
              internal::check_ray(radii_, 1, c, internal::pointwise_samples(radii_, sample),
                                  [&] { return first_root(u).value; });
          return internal::ray_problem(
              check, ray.coefficients(), radii_, c, [&](double r) { return r * w; },
              [&] { return fmt::format("({:.4f})", fmt::join(u, ", ")); }, "radius",
              vdot_violation);
        });
    if (failure.vdot_violation) *violation = check_[static_cast<size_t>(failure.ray)];
    return failure.problem;
  }

  std::string no_level() const {
    return fmt::format(
        "V̇ < 0 on all {} directions up to the search radius {:g}: no finite critical level "
        "there",
        o_.directions, o_.radius);
  }
  std::string searched() const { return fmt::format("{} directions", o_.directions); }
  std::string passed() const {
    return fmt::format("sublevel set bounded with V > 0, V̇ < 0 on {} check directions",
                       o_.verify_directions);
  }

 private:
  const Polynomial& V_;
  const VectorField& f_;
  const CriticalLevelOptions& o_;
  Eigen::MatrixXd t_;
  std::vector<double> radii_;
  std::vector<Eigen::VectorXd> directions_, check_;
  double spacing_;
};

}  // namespace

std::vector<Eigen::VectorXd> sphere_directions(int n, int count, double offset) {
  LYAPKIT_ASSERT(n >= 2 && count >= 1 && offset >= 0 && offset < 1);
  std::vector<Eigen::VectorXd> out;
  if (n == 2) {
    for (int k = 0; k < count; ++k) {
      const double theta = 2.0 * kPi * (k + offset) / count;
      out.push_back(Eigen::Vector2d(std::cos(theta), std::sin(theta)));
    }
    return out;
  }
  if (n == 3) {  // the spherical Fibonacci lattice
    const double golden = 0.5 * (1.0 + std::sqrt(5.0));
    for (int k = 0; k < count; ++k) {
      const double z = 1.0 - 2.0 * (k + 0.5) / count, rho = std::sqrt(1.0 - z * z);
      const double phi = 2.0 * kPi * std::fmod(k / golden + offset, 1.0);
      out.push_back(Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z));
    }
    return out;
  }
  // Roberts' R_n: alpha_j = φ_n^-(j+1), φ_n the positive root of x^(n+1) = x + 1.
  double phi = 2.0;
  for (int it = 0; it < 64; ++it) phi = std::pow(1.0 + phi, 1.0 / (n + 1));
  Eigen::VectorXd alpha(n);
  for (int j = 0; j < n; ++j) alpha[j] = std::pow(1.0 / phi, j + 1);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd g(n);
    for (int j = 0; j < n; ++j) {
      double s = std::fmod(offset + alpha[j] * (k + 1), 1.0);
      s = std::clamp(s, 1e-12, 1.0 - 1e-12);
      g[j] = std::sqrt(2.0) * boost::math::erf_inv(2.0 * s - 1.0);  // inverse normal CDF
    }
    out.push_back(g.normalized());
  }
  return out;
}

namespace internal {

CriticalLevelResult metric_critical_level(const Polynomial& V, const VectorField& f,
                                          const CriticalLevelOptions& options) {
  MetricRays search(V, f, options);
  return find_level(search, options);
}

double metric_sublevel_area(const Polynomial& V, double c, const CriticalLevelOptions& options) {
  const Eigen::MatrixXd t = metric_map(V, "sublevel_area");
  // A ray through the pass of V at the critical level (x_star) grazes c: a local maximum of V
  // this close below c is the region's edge there, not a way out into a far valley.
  constexpr double kGraze = 1e-3;
  const int steps = static_cast<int>(std::ceil(1.0 / options.radial_resolution));
  const int n = options.verify_directions;
  double sum = 0;
  for (const Eigen::VectorXd& u : sphere_directions(2, n, 0.5)) {
    const RayPolynomial ray = V.along(t * u);
    double rc = options.radius, before = 0;
    for (int k = 1; k <= steps; ++k) {
      double lo = options.radius * (k - 1) / steps, hi = options.radius * k / steps;
      const double v = ray.value(hi);
      if (v < c) {
        if (v < before && before >= (1 - kGraze) * c) {
          rc = lo;
          break;
        }
        before = v;
        continue;
      }
      for (int it = 0; it < 60 && hi - lo > 1e-14 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (ray.value(mid) < c ? lo : hi) = mid;
      }
      rc = 0.5 * (lo + hi);
      break;
    }
    sum += rc * rc;
  }
  return 0.5 * std::abs(t.determinant()) * sum * (2.0 * kPi / n);
}

}  // namespace internal
}  // namespace lyapkit
