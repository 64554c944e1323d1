#include "lib/lyapunov_region.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "lib/units.h"

namespace lyapkit {

double shifted_delta(double delta, double sep_delta, bool wrap) {
  double x1 = delta - sep_delta;
  if (wrap && (x1 > kPi || x1 <= -kPi)) x1 -= 2 * kPi * std::ceil((x1 - kPi) / (2 * kPi));
  return x1;
}

double LyapunovRegion::value(double delta, double omega) const {
  return V.value(shifted_delta(delta, sep_delta, wrap), omega);
}

bool LyapunovRegion::contains(double delta, double omega) const {
  const RayPolynomial ray = V.along(shifted_delta(delta, sep_delta, wrap), omega);
  for (int k = 1; k <= kRaySamples; ++k)
    if (!(ray.value(static_cast<double>(k) / kRaySamples) <= c)) return false;
  return true;
}

Eigen::VectorXd shifted_state(const Eigen::VectorXd& x, const Eigen::VectorXd& equilibrium,
                              const std::vector<std::optional<double>>& periods) {
  if (x.size() != equilibrium.size() ||
      (!periods.empty() && periods.size() != static_cast<size_t>(x.size())))
    throw Error(
        fmt::format("region: a state of {} numbers for {} states", x.size(), equilibrium.size()));
  Eigen::VectorXd y = x - equilibrium;
  for (size_t i = 0; i < periods.size(); ++i) {
    if (!periods[i]) continue;
    const double p = *periods[i], half = p / 2;
    double& v = y[static_cast<Eigen::Index>(i)];
    if (v > half || v <= -half) v -= p * std::ceil((v - half) / p);
  }
  return y;
}

double LyapunovRegionN::value(const Eigen::VectorXd& x) const {
  return V.value(shifted_state(x, equilibrium, periods));
}

bool LyapunovRegionN::contains(const Eigen::VectorXd& x) const {
  const RayPolynomialN ray = V.along(shifted_state(x, equilibrium, periods));
  for (int k = 1; k <= kRaySamples; ++k)
    if (!(ray.value(static_cast<double>(k) / kRaySamples) <= c)) return false;
  return true;
}

}  // namespace lyapkit
