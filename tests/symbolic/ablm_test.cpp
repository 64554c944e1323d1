#include "solvers/gfl/ablm.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lib/error.h"
#include "lib/gfl/model.h"
#include "lib/units.h"
#include "solvers/gfl/energy.h"

namespace lyapkit {
namespace {

StageModel post_fault() { return make_stage(Params{}, Stage::kPostFault); }

// ∫_0^1 D cos(δ_s + λΔδ − θ1) λ Δω Δδ dλ by composite Simpson (the definition in eq. (7)).
double ray_integral(const StageModel& s, double sep, double dd, double omega) {
  constexpr int kIntervals = 2000;
  const auto g = [&](double l) { return s.D * std::cos(sep + l * dd - s.theta1) * l * omega * dd; };
  double sum = g(0.0) + g(1.0);
  for (int k = 1; k < kIntervals; ++k) sum += (k % 2 ? 4.0 : 2.0) * g(double(k) / kIntervals);
  return sum / (3.0 * kIntervals);
}

TEST(Ablm, RayClosedFormMatchesTheRayIntegral) {
  constexpr double kSimpsonTolerance = 1e-10;  // h^4 with h = 5e-4, relative
  const StageModel s = post_fault();
  const double sep = *s.sep_delta();
  const AblmFunction ray(s, sep, AblmApproximation::kRay);
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.3, 5.0), Eigen::Vector2d(-1.2, -20.0),
                                   Eigen::Vector2d(2.5, 10.75), Eigen::Vector2d(1e-9, 3.0)}) {
    const double want = ray_integral(s, sep, x[0], x[1]);
    EXPECT_NEAR(ray.damping_term(x), want, kSimpsonTolerance * (1.0 + std::abs(want)))
        << x.transpose();
  }
  EXPECT_EQ(ray.damping_term({0.0, 7.0}), 0.0);
}

TEST(Ablm, TrapezoidIsTheSingleStepRuleFromTheSep) {
  const StageModel s = post_fault();
  const double sep = *s.sep_delta();
  const AblmFunction trapezoid(s, sep, AblmApproximation::kTrapezoid);
  const Eigen::Vector2d x(0.8, -6.0);
  EXPECT_DOUBLE_EQ(trapezoid.damping_term(x),
                   0.5 * s.D * std::cos(sep + 0.8 - s.theta1) * -6.0 * 0.8);
}

TEST(Ablm, ValueIsEnergyPlusDampingAndCriticalLevelIsTheUepPotential) {
  const StageModel s = post_fault();
  const double sep = *s.sep_delta();
  const EnergyFunction energy(s, sep);
  for (const AblmApproximation a : {AblmApproximation::kRay, AblmApproximation::kTrapezoid}) {
    const AblmFunction v(s, sep, a);
    const Eigen::Vector2d x(0.4, 3.0);
    EXPECT_DOUBLE_EQ(v.value(x), 4.5 + energy.potential(sep + 0.4) + v.damping_term(x));
    EXPECT_EQ(v.value({0.0, 0.0}), 0.0);
    // P_m > 0: the UEP at δ_u (not δ_u − 2π) is the closest one.
    EXPECT_NEAR(v.closest_uep(), *s.uep_delta(), 1e-12);
    EXPECT_DOUBLE_EQ(v.critical_level(), energy.potential(*s.uep_delta()));
    EXPECT_NEAR(v.value({v.closest_uep() - sep, 0.0}), v.critical_level(), 1e-12);
    EXPECT_GT(v.critical_level(), 0.0);
  }
  EXPECT_STREQ(ablm_approximation_name(AblmApproximation::kRay), "ray");
}

}  // namespace
}  // namespace lyapkit
