#include "solvers/flow/classify.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <cmath>
#include <utility>

#include "lib/error.h"
#include "lib/units.h"
#include "solvers/flow/classify_internal.h"
#include "solvers/flow/integrator_internal.h"

namespace lyapkit {

void ClassifyOptions::validate(const char* where) const {
  if (!(t_max > 0 && t_max <= kMaxClassifyTime))
    throw Error(fmt::format("{}: classify.t_max must be in (0, {:g}] s, got {:g}", where,
                            kMaxClassifyTime, t_max));
  if (max_revolutions < 1 || max_revolutions > kMaxRevolutions)
    throw Error(fmt::format("{}: classify.max_revolutions must be in [1, {}], got {}", where,
                            kMaxRevolutions, max_revolutions));
  if (!(capture_radius > 0 && std::isfinite(capture_radius)))
    throw Error(fmt::format("{}: classify.capture_radius must be a finite number > 0, got {:g}",
                            where, capture_radius));
  ode.validate(where);
}

namespace {

// Throws Error unless the linearisation at sep is Hurwitz; returns it.
Eigen::MatrixXd stable_linearisation(const System& stage, const Eigen::VectorXd& sep) {
  const Eigen::MatrixXd a = stage.jacobian(sep);
  if (!is_hurwitz(a))
    throw Error(fmt::format(
        "classify: {}: the equilibrium ({}) is not asymptotically stable (eigenvalues {})",
        stage.name(), fmt::join(sep.data(), sep.data() + sep.size(), ", "), eigenvalues_text(a)));
  return a;
}

// classify of any System with the ellipsoid capture.
Outcome classify_system(const System& stage, const Eigen::VectorXd& sep, const Eigen::VectorXd& x0,
                        const ClassifyOptions& options) {
  const int n = stage.dimension();
  const CaptureEllipsoid capture = capture_ellipsoid(stage, sep, options.capture_radius);
  int first_periodic = -1;
  for (int i = n - 1; i >= 0; --i)
    if (stage.states()[static_cast<size_t>(i)].period) first_periodic = i;
  auto period = [&](int i) { return stage.states()[static_cast<size_t>(i)].period; };

  Outcome out;
  std::vector<Eigen::VectorXd> path;
  if (options.record_path) path.push_back(x0);
  double last_first = first_periodic >= 0 ? x0[first_periodic] : 0.0;
  std::vector<int> k(static_cast<size_t>(n));
  auto observe = [&](double t, const StateRef& x) {
    if (options.record_path) path.emplace_back(x);
    if (first_periodic >= 0) last_first = x[first_periodic];
    Eigen::VectorXd e = x - sep;
    for (int i = 0; i < n; ++i) {
      const auto p = period(i);
      if (p) {
        k[static_cast<size_t>(i)] = static_cast<int>(std::round(e[i] / *p));
        if (std::abs(e[i]) > *p * options.max_revolutions) {
          out = {false, 0, t,
                 fmt::format("loss of synchronism: {} more than {} periods from the SEP",
                             stage.states()[static_cast<size_t>(i)].name, options.max_revolutions)};
          return false;
        }
        e[i] -= k[static_cast<size_t>(i)] * *p;
      } else if (std::abs(e[i]) > kDivergedDistance) {
        out = {false, 0, t,
               fmt::format("diverged: {} more than {:g} from the SEP",
                           stage.states()[static_cast<size_t>(i)].name, kDivergedDistance)};
        return false;
      }
    }
    if (e.dot(capture.P * e) < capture.rho) {
      const int k0 = first_periodic >= 0 ? k[static_cast<size_t>(first_periodic)] : 0;
      out = {true, k0, t, fmt::format("settled on SEP {:+d}", k0)};
      out.shifts = k;
      return false;
    }
    return true;
  };
  const IntegrationEnd end =
      integrate(stage, x0, 0.0, options.t_max, options.ode, {}, observe, "classify");
  if (end.non_finite)
    out = {false, 0, end.t,
           fmt::format("diverged: the state became non-finite after {:g} s", end.t)};
  else if (!end.observer_stop)
    out = {false, 0, end.t,
           fmt::format("loss of synchronism: not settled within {:g} s", options.t_max)};
  if (first_periodic >= 0)
    out.slips =
        static_cast<int>(std::trunc((last_first - x0[first_periodic]) / *period(first_periodic)));
  out.path = std::move(path);
  return out;
}

}  // namespace

namespace internal {

Outcome classify_swing(const SwingForm& form, double sep_delta, const Vec2& x0,
                       const ClassifyOptions& options) {
  options.validate("classify");
  if (!(std::isfinite(sep_delta) && x0.allFinite()))
    throw Error(fmt::format("classify: sep_delta and x0 must be finite, got {:g} and ({:g}, {:g})",
                            sep_delta, x0[0], x0[1]));
  // √(−∂(dω/dt)/∂δ) at the SEP (ω = 0 there).
  const double omega_n = std::sqrt(form.Pe * std::cos(sep_delta - form.theta1));
  const double slip_limit = 2.0 * kPi * options.max_revolutions;
  Outcome out;
  std::vector<Eigen::VectorXd> path;
  if (options.record_path) path.emplace_back(x0);
  double last_delta = x0[0];
  auto observe = [&](double t, const Vec2& x) {
    last_delta = x[0];
    if (options.record_path) path.emplace_back(x);
    const double k = std::round((x[0] - sep_delta) / (2.0 * kPi));
    if (std::abs(x[0] - sep_delta - 2.0 * kPi * k) < options.capture_radius &&
        std::abs(x[1]) < options.capture_radius * omega_n) {
      out = {true, static_cast<int>(k), t, fmt::format("settled on SEP {:+d}", int(k))};
      out.shifts = {static_cast<int>(k), 0};
      return false;
    }
    if (std::abs(x[0] - sep_delta) > slip_limit) {
      out = {false, 0, t,
             fmt::format("loss of synchronism: delta more than {} turns from the SEP",
                         options.max_revolutions)};
      return false;
    }
    return true;
  };
  const auto rhs = [&form](const Vec2& x) {
    const auto f = form.rhs(x[0], x[1]);
    return Vec2(f[0], f[1]);
  };
  const auto end = integrate_field(rhs, x0, 0.0, options.t_max, options.ode, {}, observe);
  if (!end.observer_stop)
    out = {false, 0, end.t,
           fmt::format("loss of synchronism: not settled within {} s", options.t_max)};
  out.slips = static_cast<int>(std::trunc((last_delta - x0[0]) / (2.0 * kPi)));
  out.path = std::move(path);
  return out;
}

}  // namespace internal

CaptureEllipsoid capture_ellipsoid(const System& stage, const Eigen::VectorXd& sep,
                                   double capture_radius) {
  stage.require_state(sep, "capture_ellipsoid: sep");
  if (!(capture_radius > 0 && std::isfinite(capture_radius)))
    throw Error(fmt::format(
        "capture_ellipsoid: capture_radius must be a finite number > 0, got {:g}", capture_radius));
  const int n = stage.dimension();
  const Eigen::MatrixXd a = stable_linearisation(stage, sep);
  CaptureEllipsoid e;
  e.P = lyapunov_matrix(a, Eigen::MatrixXd::Identity(n, n), "classify");
  // Half-width of {eᵀPe < ρ} along state 1 is sqrt(ρ (P⁻¹)_11).
  const double extent = e.P.inverse()(0, 0);
  e.rho = capture_radius * capture_radius / extent;
  return e;
}

Outcome classify(const System& stage, const Eigen::VectorXd& sep, const Eigen::VectorXd& x0,
                 const ClassifyOptions& options) {
  options.validate("classify");
  stage.require_state(sep, "classify: sep");
  stage.require_state(x0, "classify: x0");
  if (!sep.allFinite() || !x0.allFinite())
    throw Error("classify: sep and x0 must be finite states");
  if (const std::optional<SwingForm> form = stage.swing_form()) {
    stable_linearisation(stage, sep);
    return internal::classify_swing(*form, sep[0], Vec2(x0), options);
  }
  return classify_system(stage, sep, x0, options);
}

}  // namespace lyapkit
