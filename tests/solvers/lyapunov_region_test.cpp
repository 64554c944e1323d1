// The Zubov region (lib/lyapunov_region.h) against the exact TRM domain: every state it
// accepts is in the domain (conservative), and the far-away valleys where the truncated V
// dips below c are rejected, where a plain V ≤ c test would accept them.
#include "lib/lyapunov_region.h"

#include <gtest/gtest.h>

#include <random>

#include "lib/units.h"
#include "solvers/trm.h"
#include "solvers/zubov_lyapunov.h"

namespace lyapkit {
namespace {

TEST(LyapunovRegion, IsInsideTheExactDomainAndRejectsFarValleys) {
  const GflModel model{Params{}};
  const ZubovLyapunov zubov = build_zubov_lyapunov(model, {}, "test");  // M = 16, φ = (1, 0, 0.05)
  ASSERT_TRUE(zubov.level.verified);
  const LyapunovRegion region{zubov.zu.V, *zubov.level.c, model.sep_delta(), true};
  const StabilityDomain domain = trm(model);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> dx(-kPi, kPi), w(-40.0, 40.0);
  int inside = 0, valleys = 0;
  for (int k = 0; k < 20000; ++k) {
    const double delta = model.sep_delta() + dx(rng), omega = w(rng);
    if (region.contains(delta, omega)) {
      ++inside;
      EXPECT_TRUE(domain.contains({delta, omega})) << delta << ", " << omega;
    } else if (region.value(delta, omega) <= region.c && !domain.contains({delta, omega})) {
      ++valleys;  // V ≤ c, yet outside the true domain: a plain sublevel test would be wrong
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(valleys, 0);
}

TEST(LyapunovRegion, WrapsTheAngleToMinusPiPi) {
  EXPECT_NEAR(shifted_delta(1.0 + kPi, 1.0), kPi, 1e-15);
  EXPECT_NEAR(shifted_delta(1.0 + kPi + 1e-9, 1.0), -kPi + 1e-9, 1e-12);
  EXPECT_NEAR(shifted_delta(1.0 + 0.5 + 4 * kPi, 1.0), 0.5, 1e-14);
  EXPECT_DOUBLE_EQ(shifted_delta(5.0, 1.0, false), 4.0);
}

}  // namespace
}  // namespace lyapkit
