// Dormand–Prince integration and event location against closed-form solutions.
#include "solvers/integrator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lyapkit {
namespace {

// Harmonic oscillator x'' = −x: x = cos t, v = −sin t.
Vec2 oscillator(const Vec2& x) { return {x[1], -x[0]}; }

TEST(Integrate, ReachesEndTimeAccurately) {
  const auto end = integrate(oscillator, {1.0, 0.0}, 0.0, 10.0, OdeOptions{});
  EXPECT_EQ(end.event, -1);
  EXPECT_DOUBLE_EQ(end.t, 10.0);
  EXPECT_NEAR(end.x[0], std::cos(10.0), 1e-7);
  EXPECT_NEAR(end.x[1], -std::sin(10.0), 1e-7);
}

TEST(Integrate, LocatesEventOnDenseOutput) {
  // x = cos t first crosses 0.5 at t = π/3.
  const auto end = integrate(oscillator, {1.0, 0.0}, 0.0, 10.0, OdeOptions{},
                             {[](double, const Vec2& x) { return x[0] - 0.5; }});
  EXPECT_EQ(end.event, 0);
  EXPECT_NEAR(end.t, std::acos(0.5), 1e-8);
  EXPECT_NEAR(end.x[0], 0.5, 1e-8);
}

TEST(Integrate, ObserverCanStop) {
  int calls = 0;
  const auto end =
      integrate(oscillator, {1.0, 0.0}, 0.0, 10.0, OdeOptions{}, {}, [&](double t, const Vec2&) {
        ++calls;
        return t < 1.0;
      });
  EXPECT_TRUE(end.observer_stop);
  EXPECT_GE(end.t, 1.0);
  EXPECT_LT(end.t, 1.0 + OdeOptions{}.max_step + 1e-12);
  EXPECT_GT(calls, 1);
}

}  // namespace
}  // namespace lyapkit
