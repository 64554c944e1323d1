// The Zubov pipeline for model files (solvers/methods/zubov_lyapunov.h): van der Pol's regions
// against the limit cycle this test integrates itself, the default φ, the verdicts, bad options.
#include "solvers/methods/zubov_lyapunov.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lib/error.h"
#include "lib/lyapunov_region.h"

namespace lyapkit {
namespace {

std::string model_path(const std::string& name) {
  return std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml";
}

using Point = Eigen::Vector2d;

// The forward van der Pol system (μ = 1), ẋ1 = x2, ẋ2 = −x1 + (1 − x1²) x2: the reversed
// model's vector field negated, written out here independently of the model file.
Point forward_vdp(const Point& x) { return {x[1], -x[0] + (1 - x[0] * x[0]) * x[1]}; }

Point rk4(const Point& x, double h) {
  const Point k1 = forward_vdp(x), k2 = forward_vdp(x + h / 2 * k1),
              k3 = forward_vdp(x + h / 2 * k2), k4 = forward_vdp(x + h * k3);
  return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

// One revolution of the attracting limit cycle: 60 s from (0.5, 0) (the cycle attracts with
// Floquet exponent ≈ −1 per period), then from one upward crossing of x2 = 0 to the next.
std::vector<Point> limit_cycle() {
  constexpr double kStep = 1e-3;  // s; RK4's error ~1e-12 per step on this smooth orbit
  Point x(0.5, 0.0);
  for (int k = 0; k < 60000; ++k) x = rk4(x, kStep);
  const auto up_crossing = [](const Point& a, const Point& b) { return a[1] < 0 && b[1] >= 0; };
  for (Point next = rk4(x, kStep); !up_crossing(x, next); next = rk4(x, kStep)) x = next;
  std::vector<Point> cycle = {rk4(x, kStep)};
  for (;;) {
    const Point next = rk4(cycle.back(), kStep);
    if (up_crossing(cycle.back(), next) && cycle.size() > 100) break;
    cycle.push_back(next);
  }
  return cycle;
}

// Ray casting: p strictly inside the closed polygon.
bool inside_polygon(const std::vector<Point>& poly, const Point& p) {
  bool inside = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point &a = poly[i], &b = poly[j];
    if ((a[1] > p[1]) != (b[1] > p[1]) &&
        p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0])
      inside = !inside;
  }
  return inside;
}

TEST(ZubovLyapunov, VanDerPolRegionsLieInsideTheLimitCycle) {
  const std::vector<Point> cycle = limit_cycle();
  // The cycle of μ = 1 has period 6.6633 s and amplitude 2.0086 in x1 (classical values).
  constexpr double kPeriodTolerance = 2e-3;  // s: two steps of the recorded revolution
  EXPECT_NEAR(static_cast<double>(cycle.size()) * 1e-3, 6.6633, kPeriodTolerance);
  double amplitude = 0;
  for (const Point& p : cycle) amplitude = std::max(amplitude, std::abs(p[0]));
  EXPECT_NEAR(amplitude, 2.0086, 1e-3);

  const ModelFile model = ModelFile::load(model_path("vanderpol"));
  for (int degree : {4, 6, 8, 10, 12}) {
    ZubovLyapunovOptions options;
    options.degree = degree;
    const ZubovLyapunov build = build_zubov_lyapunov(model.scenario(), options, "test");
    ASSERT_TRUE(build.verdict().verified) << "M = " << degree << ": " << build.level.message;
    const LyapunovRegion region{build.zu.V,
                                *build.level.c,
                                Eigen::Vector2d::Zero(),
                                {},
                                level_domain(build.zu.V, kLevelRadius)};
    // The boundary of the star-shaped region on 720 rays: the first exit from V <= c.
    for (int k = 0; k < 720; ++k) {
      const double angle = 2 * M_PI * k / 720;
      const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
      constexpr double kMarch = 1e-3;  // radial step of the boundary search
      double r = kMarch;
      while (region.V.value(r * u) <= region.c && r < 10) r += kMarch;
      ASSERT_LT(r, 10) << "M = " << degree << ": region unbounded along angle " << angle;
      const Point boundary = r * u;
      EXPECT_TRUE(inside_polygon(cycle, boundary))
          << "M = " << degree << ": boundary point (" << boundary.transpose()
          << ") outside the limit cycle";
      EXPECT_TRUE(region.contains(boundary - kMarch * u)) << "M = " << degree;
    }
  }
}

TEST(ZubovLyapunov, DefaultPhiIsTheGflDefaultExtended) {
  EXPECT_EQ(default_phi(2), (std::vector<double>{1, 0, 0.05}));
  EXPECT_EQ(default_phi(3), (std::vector<double>{1, 0, 0, 0.05, 0, 0.05}));
}

TEST(ZubovLyapunov, VerdictsNeedAVerifiedLevel) {
  EXPECT_FALSE(zubov_verdict(std::nullopt, true, true).verified);
  EXPECT_FALSE(zubov_verdict(0.5, false, true).conservative);
  EXPECT_FALSE(zubov_verdict(0.5, true, false).conservative);
  EXPECT_TRUE(zubov_verdict(0.5, true, true).conservative);
  EXPECT_EQ(verified_level(0.5, true, "V", "ok"), 0.5);
  EXPECT_THROW(verified_level(0.5, false, "V", "unbounded"), Error);
}

TEST(ZubovLyapunov, RejectsBadOptionsNamingTheField) {
  const ModelFile model = ModelFile::load(model_path("gfl_pll_lpf"));
  ZubovLyapunovOptions options;
  options.degree = 41;
  EXPECT_THROW(build_zubov_lyapunov(model.scenario(), options, "test"), Error);
  options.degree = 6;
  options.phi = {1, 0, 0.05};  // 2-state φ for 3 states
  try {
    build_zubov_lyapunov(model.scenario(), options, "test");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("test: phi takes the 6 coefficients"), std::string::npos)
        << e.what();
  }
  options.phi = {1, 0, 0, -1, 0, 1};  // not positive definite
  EXPECT_THROW(build_zubov_lyapunov(model.scenario(), options, "test"), Error);
}

}  // namespace
}  // namespace lyapkit
