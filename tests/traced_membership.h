// Shared test check (tests/solvers/trm_*_test.cpp): a traced stability domain's membership
// against an independent decision (the test's own simulation), on random states away from the
// traced curves, where tracing error could put a state on either side.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "lib/units.h"
#include "solvers/domain/trm.h"

namespace lyapkit::test {

// Draws x = (delta, omega) from `rng` until `count` states lie at least `margin` from every
// traced boundary point (and, with `orbits`, every periodic orbit point, shifted by k·2π,
// |k| ≤ 3), distance in (rad, (rad/s)/10); expects domain.contains(x) == settles(x) for each.
// Returns how many of them were inside.
template <class Settles>
int expect_membership_away_from_curves(const StabilityDomain& domain, std::mt19937& rng,
                                       std::uniform_real_distribution<double>& delta,
                                       std::uniform_real_distribution<double>& omega, int count,
                                       double margin, bool orbits, Settles settles) {
  int checked = 0, inside = 0;
  while (checked < count) {
    const Vec2 x(delta(rng), omega(rng));
    double near = INFINITY;
    for (const ManifoldBranch& b : domain.boundary())
      for (const Vec2& p : b.points)
        near = std::min(near, std::hypot(p[0] - x[0], (p[1] - x[1]) / 10.0));
    if (orbits)
      for (const PeriodicOrbit& o : domain.orbits())
        for (const Vec2& p : o.points)
          for (int k = -3; k <= 3; ++k)
            near = std::min(near, std::hypot(p[0] + 2 * kPi * k - x[0], (p[1] - x[1]) / 10.0));
    if (near < margin) continue;
    ++checked;
    const bool in = domain.contains(x);
    inside += in;
    EXPECT_EQ(in, settles(x)) << "state (" << x[0] << ", " << x[1] << ")";
  }
  return inside;
}

}  // namespace lyapkit::test
