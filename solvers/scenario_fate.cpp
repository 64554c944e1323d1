#include "solvers/scenario_fate.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <cmath>

#include "lib/error.h"
#include "solvers/integrator_n.h"

namespace lyapkit {

CaptureEllipsoid capture_ellipsoid(const System& stage, const Eigen::VectorXd& sep,
                                   double capture_radius) {
  stage.require_state(sep, "capture_ellipsoid: sep");
  if (!(capture_radius > 0 && std::isfinite(capture_radius)))
    throw Error(fmt::format(
        "capture_ellipsoid: capture_radius must be a finite number > 0, got {:g}", capture_radius));
  const int n = stage.dimension();
  const Eigen::MatrixXd a = stage.jacobian(sep);
  if (!is_hurwitz(a))
    throw Error(fmt::format(
        "classify_n: {}: the equilibrium ({}) is not asymptotically stable (eigenvalues {})",
        stage.name(), fmt::join(sep.data(), sep.data() + n, ", "), eigenvalues_text(a)));
  CaptureEllipsoid e;
  e.P = lyapunov_matrix(a, Eigen::MatrixXd::Identity(n, n), "classify_n");
  // Half-width of {eᵀPe < ρ} along state 1 is sqrt(ρ (P⁻¹)_11).
  const double extent = e.P.inverse()(0, 0);
  e.rho = capture_radius * capture_radius / extent;
  return e;
}

Outcome classify_n(const System& stage, const Eigen::VectorXd& sep, const Eigen::VectorXd& x0,
                   const ClassifyOptions& options) {
  options.validate("classify_n");
  stage.require_state(sep, "classify_n: sep");
  stage.require_state(x0, "classify_n: x0");
  if (!sep.allFinite() || !x0.allFinite())
    throw Error("classify_n: sep and x0 must be finite states");
  const int n = stage.dimension();
  const CaptureEllipsoid capture = capture_ellipsoid(stage, sep, options.capture_radius);
  int first_periodic = -1;
  for (int i = n - 1; i >= 0; --i)
    if (stage.states()[static_cast<size_t>(i)].period) first_periodic = i;
  auto period = [&](int i) { return stage.states()[static_cast<size_t>(i)].period; };

  Outcome out;
  double last_first = first_periodic >= 0 ? x0[first_periodic] : 0.0;
  std::vector<int> k(static_cast<size_t>(n));
  auto observe = [&](double t, const Eigen::VectorXd& x) {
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
  const IntegrationEndN end =
      integrate_n(stage, x0, 0.0, options.t_max, options.ode, {}, observe, "classify_n");
  if (end.non_finite)
    out = {false, 0, end.t,
           fmt::format("diverged: the state became non-finite after {:g} s", end.t)};
  else if (!end.observer_stop)
    out = {false, 0, end.t,
           fmt::format("loss of synchronism: not settled within {:g} s", options.t_max)};
  if (first_periodic >= 0)
    out.slips =
        static_cast<int>(std::trunc((last_first - x0[first_periodic]) / *period(first_periodic)));
  return out;
}

}  // namespace lyapkit
