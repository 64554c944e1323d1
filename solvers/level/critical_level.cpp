#include "solvers/level/critical_level.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <nlopt.hpp>

#include "lib/enum_names.h"
#include "lib/error.h"
#include "lib/poly/two_variable_internal.h"
#include "lib/sincos_batch.h"
#include "solvers/level/critical_level_internal.h"

namespace lyapkit {

namespace {

// kBox needs a 2-state V (the box is (δ, ω)): its kernel runs on the dense layout.
Polynomial2 box_polynomial(const Polynomial& V, const char* where) {
  if (V.dimension() != 2)
    throw Error(fmt::format("{}: geometry box rays needs a V of 2 variables, got {}", where,
                            V.dimension()));
  return dense2(V, where);
}

void require_box(const CriticalLevelOptions& options, const char* where) {
  if (options.geometry != LevelRays::kBox)
    throw Error(fmt::format("{}: geometry must be box rays (a ray angle θ of the box)", where));
}

// A swing-form stage in x1 − sep, with its batch form (sin and cos by sincos_batch: within 2
// ulp of the point form).
VectorField swing_field(const SwingForm& swing, double sep) {
  auto point = [swing, sep](const Eigen::VectorXd& x) {
    const std::array<double, 2> f = swing.rhs(x[0] + sep, x[1]);
    return Eigen::VectorXd(Eigen::Vector2d(f[0], f[1]));
  };
  auto batch = [swing, sep](int n, const double* x, double* dx) {
    constexpr int kChunk = 64;
    double a[kChunk], s[kChunk], c[kChunk];
    for (int k0 = 0; k0 < n; k0 += kChunk) {
      const int m = std::min(kChunk, n - k0);
      for (int k = 0; k < m; ++k) a[k] = x[k0 + k] + sep - swing.theta1;
      sincos_batch(m, a, s, c);
      for (int k = 0; k < m; ++k) {
        const double omega = x[n + k0 + k];
        dx[k0 + k] = omega;
        dx[n + k0 + k] = swing.Pm - swing.Pe * s[k] - swing.D * c[k] * omega;
      }
    }
  };
  return VectorField(point, batch);
}

}  // namespace

namespace internal {

namespace {

using Function = std::function<double(const double*)>;

double call(unsigned, const double* x, double*, void* f) {
  return (*static_cast<const Function*>(f))(x);
}

}  // namespace

void minimise(const LocalSearch& search, std::vector<double>& x) {
  try {
    const bool constrained = static_cast<bool>(search.constraint);
    nlopt::opt opt(constrained ? nlopt::LN_COBYLA : nlopt::LN_NELDERMEAD,
                   static_cast<unsigned>(x.size()));
    opt.set_min_objective(call, const_cast<Function*>(&search.objective));
    if (constrained)
      opt.add_equality_constraint(call, const_cast<Function*>(&search.constraint), 1e-12);
    opt.set_lower_bounds(search.lower);
    opt.set_upper_bounds(search.upper);
    opt.set_initial_step(search.step);
    opt.set_xtol_rel(search.xtol_rel);
    opt.set_xtol_abs(search.xtol_abs);
    opt.set_ftol_rel(search.ftol_rel);
    opt.set_maxeval(search.max_evaluations);
    double fx = 0;
    try {
      opt.optimize(x, fx);
    } catch (const nlopt::roundoff_limited&) {
      // x holds the best point found; still usable.
    }
  } catch (const std::exception& e) {
    throw Error(fmt::format("critical_level: NLopt failed: {}", e.what()));
  }
}

}  // namespace internal

VectorField post_fault_field(const FaultScenario& scenario) {
  const Eigen::VectorXd& sep = scenario.post_fault_equilibrium();
  if (const std::optional<SwingForm> swing = scenario.stage(Stage::kPostFault).swing_form())
    return swing_field(*swing, sep[0]);
  return [scenario, sep](const Eigen::VectorXd& x) {
    return scenario.stage(Stage::kPostFault).rhs(x + sep);
  };
}

VectorField shifted_field(const System& system, const Eigen::VectorXd& equilibrium) {
  if (equilibrium.size() != system.dimension())
    throw Error(fmt::format("shifted_field: equilibrium has {} numbers, {} has {} states",
                            equilibrium.size(), system.name(), system.dimension()));
  return [&system, equilibrium](const Eigen::VectorXd& x) { return system.rhs(x + equilibrium); };
}

CriticalLevelOptions CriticalLevelOptions::box_rays(int rays) {
  CriticalLevelOptions o;
  o.rays = rays;
  return o;
}

CriticalLevelOptions CriticalLevelOptions::metric_rays() {
  CriticalLevelOptions o;
  o.geometry = LevelRays::kMetric;
  o.radial_resolution = 1e-3;
  return o;
}

void CriticalLevelOptions::validate(const char* where) const {
  const auto require = [where](bool ok, const char* field, const char* rule, double got) {
    if (!ok) throw Error(fmt::format("{}: {} must be {}, got {}", where, field, rule, got));
  };
  const bool box = geometry == LevelRays::kBox;
  require(box || geometry == LevelRays::kMetric, "geometry", "box or metric rays",
          static_cast<int>(geometry));
  require(rays >= kMinLevelRays && rays <= kMaxLevelRays, "rays", "8..100000", rays);
  require(verify_rays >= kMinLevelRays && verify_rays <= kMaxLevelRays, "verify_rays", "8..100000",
          verify_rays);
  require(std::isfinite(delta_max) && delta_max > 0, "delta_max", "a finite number > 0 (rad)",
          delta_max);
  require(std::isfinite(omega_max) && omega_max > 0, "omega_max", "a finite number > 0 (rad/s)",
          omega_max);
  require(std::isfinite(radius) && radius > 0, "radius", "a finite number > 0 (sqrt of V_2)",
          radius);
  require(directions >= 8 && directions <= kMaxLevelDirections, "directions", "8..1000000",
          directions);
  require(verify_directions >= 8 && verify_directions <= kMaxLevelDirections, "verify_directions",
          "8..1000000", verify_directions);
  require(r_min > 0 && r_min < 1, "r_min", "in (0, 1)", r_min);
  require(radial_growth > 0 && radial_growth <= 1, "radial_growth", "in (0, 1]", radial_growth);
  require(radial_resolution >= 1e-6 && radial_resolution <= 0.1, "radial_resolution",
          "in [1e-6, 0.1]", radial_resolution);
  if (box)
    require(refine_starts >= 0 && refine_starts <= rays, "refine_starts", "0..rays", refine_starts);
  else
    require(refine_starts >= 0 && refine_starts <= directions, "refine_starts", "0..directions",
            refine_starts);
  require(threads >= 1 && threads <= kMaxLevelThreads, "threads", "1..64", threads);
}

const char* critical_level_status_name(CriticalLevelStatus status) {
  static constexpr EnumNames<CriticalLevelStatus, 3> kNames{
      {{CriticalLevelStatus::kOk, "ok"},
       {CriticalLevelStatus::kUnverified, "unverified"},
       {CriticalLevelStatus::kNoCriticalPoint, "no-critical-point"}}};
  return enum_name(kNames, status);
}

CriticalLevelResult critical_level(const Polynomial& V, const VectorField& f,
                                   const CriticalLevelOptions& options) {
  options.validate("critical_level");
  if (V.degree() < 2 || V.dimension() < 2)
    throw Error(
        fmt::format("critical_level: V must have ≥ 2 variables and degree ≥ 2, got {} and {}",
                    V.dimension(), V.degree()));
  if (!f) throw Error("critical_level: no vector field given");
  if (options.geometry == LevelRays::kBox)
    return internal::box_critical_level(box_polynomial(V, "critical_level"), f, options);
  return internal::metric_critical_level(V, f, options);
}

std::optional<double> level_crossing(const Polynomial& V, double c, double theta,
                                     const CriticalLevelOptions& options) {
  options.validate("level_crossing");
  require_box(options, "level_crossing");
  return internal::box_level_crossing(box_polynomial(V, "level_crossing"), c, theta, options);
}

double sublevel_area(const Polynomial& V, double c, const CriticalLevelOptions& options) {
  options.validate("sublevel_area");
  if (options.geometry == LevelRays::kBox)
    return internal::box_sublevel_area(box_polynomial(V, "sublevel_area"), c, options);
  if (V.dimension() != 2)
    throw Error(fmt::format("sublevel_area: V must have 2 states, got {}", V.dimension()));
  return internal::metric_sublevel_area(V, c, options);
}

std::vector<Eigen::Vector2d> sublevel_boundary(const Polynomial& V, double c,
                                               const CriticalLevelOptions& options) {
  options.validate("sublevel_boundary");
  require_box(options, "sublevel_boundary");
  return internal::box_sublevel_boundary(box_polynomial(V, "sublevel_boundary"), c, options);
}

std::vector<Eigen::Vector2d> sublevel_boundary(
    const std::function<double(const Eigen::Vector2d&)>& V, double c,
    const CriticalLevelOptions& options) {
  options.validate("sublevel_boundary");
  require_box(options, "sublevel_boundary");
  if (!V) throw Error("sublevel_boundary: no function V given");
  return internal::box_sublevel_boundary(V, c, options);
}

}  // namespace lyapkit
