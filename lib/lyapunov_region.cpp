#include "lib/lyapunov_region.h"

#include <cmath>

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

}  // namespace lyapkit
