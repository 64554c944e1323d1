// The negative-damping problem (paper §IV.A) shown, not hidden: the energy function without
// its damping term increases inside its own closest-UEP region; a verified Zubov V does not.
#include "solvers/level/lyapunov_check.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lib/gfl/gfl_system.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/gfl/ablm.h"
#include "symbolic/dynamics.h"
#include "symbolic/zubov.h"

namespace lyapkit {
namespace {

const GflModel& model() {
  static const GflModel m{Params{}};
  return m;
}

TEST(LyapunovCheck, EnergyFunctionWithoutDampingIncreasesWhereDampingIsNegative) {
  const StageModel& s = model().stage(Stage::kPostFault);
  const AblmFunction energy(s, model().sep_delta(), AblmApproximation::kNone);
  const auto violation = worst_violation(
      lyapunov_violations([&](const Vec2& x) { return energy.value(x); }, energy.critical_level(),
                          post_fault_field(gfl_scenario(model()))));
  ASSERT_TRUE(violation.has_value());
  const double delta = model().sep_delta() + violation->x[0], omega = violation->x[1];
  EXPECT_LT(std::cos(delta - s.theta1), 0.0);  // it sits where D' = D cos(δ − θ1) < 0
  // Independent: for ½ω² + potential, V̇ = −D cos(δ − θ1) ω² exactly.
  const double exact = -s.D * std::cos(delta - s.theta1) * omega * omega;
  EXPECT_NEAR(violation->vdot, exact, 1e-5 * std::abs(exact));
  EXPECT_LT(violation->value, energy.critical_level());
}

TEST(LyapunovCheck, VerifiedZubovFunctionHasNoViolation) {
  const VectorField f = post_fault_field(gfl_scenario(model()));
  ZubovOptions options;  // M = 16, φ = (1, 0, 0.05)
  options.arithmetic = Arithmetic::kDouble;
  const Polynomial2 V = dense2(
      zubov(taylor_gfl(model().stage(Stage::kPostFault), model().sep_delta(), {15}), options).V,
      "test");
  const CriticalLevelResult level = critical_level(graded(V), f);
  ASSERT_TRUE(level.verified);
  EXPECT_FALSE(worst_violation(lyapunov_violations(
                                   [&](const Vec2& x) { return V.value(x[0], x[1]); }, *level.c, f))
                   .has_value());
}

TEST(LyapunovCheck, ListsEveryViolationOfTheOriginsRegion) {
  // V = x1² + x2² grows along f(x) = x: V̇ = 2V > 0 at every sample of {V < 1} but the origin,
  // and {V < 1} is one disc, so the list holds exactly those grid points.
  LyapunovCheckOptions o;
  o.delta_max = o.omega_max = 2.0;
  o.samples = 41;
  const auto violations = lyapunov_violations([](const Vec2& x) { return x.squaredNorm(); }, 1.0,
                                              [](const Vec2& x) { return Vec2(x); }, o);
  int inside = 0;
  for (int a = 0; a < o.samples; ++a)
    for (int b = 0; b < o.samples; ++b)
      if (Vec2(2.0 * (2.0 * a / 40 - 1.0), 2.0 * (2.0 * b / 40 - 1.0)).squaredNorm() < 1.0)
        ++inside;
  EXPECT_EQ(violations.size(), static_cast<size_t>(inside - 1));
  for (const LyapunovViolation& v : violations) {
    EXPECT_NEAR(v.vdot, 2.0 * v.x.squaredNorm(), 1e-8);
    EXPECT_LT(v.value, 1.0);
  }
  const auto worst = worst_violation(violations);
  ASSERT_TRUE(worst.has_value());
  for (const LyapunovViolation& v : violations) EXPECT_LE(v.vdot, worst->vdot);
}

}  // namespace
}  // namespace lyapkit
