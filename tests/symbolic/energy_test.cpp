#include "solvers/gfl/energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/model.h"
#include "lib/units.h"

namespace lyapkit {
namespace {

StageModel post_fault() { return make_stage(Params{}, Stage::kPostFault); }

// Samples of an RK4 trajectory of eq. (3) from x0 (absolute coordinates).
std::vector<Eigen::Vector2d> trajectory(const StageModel& s, Eigen::Vector2d x, double t_end,
                                        double dt) {
  std::vector<Eigen::Vector2d> out{x};
  for (double t = 0.0; t < t_end; t += dt) {
    const Eigen::Vector2d k1 = s.rhs(x), k2 = s.rhs(x + 0.5 * dt * k1),
                          k3 = s.rhs(x + 0.5 * dt * k2), k4 = s.rhs(x + dt * k3);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    out.push_back(x);
  }
  return out;
}

TEST(EnergyFunction, WithThePathIntegralIsConservedAlongATrajectory) {
  // dV_tr/dt = 0 along eq. (3); the trapezoid rule over 1e-4 s samples is accurate to ~1e-6.
  constexpr double kQuadratureTolerance = 1e-5;
  const StageModel s = post_fault();
  const EnergyFunction energy(s, *s.sep_delta());
  const Eigen::Vector2d start(*s.sep_delta(), 8.0);
  const auto path = trajectory(s, start, 0.3, 1e-4);
  EXPECT_NEAR(energy.along_path(path), 0.5 * 8.0 * 8.0, kQuadratureTolerance * 32.0);
}

TEST(EnergyFunction, DampingTurnsNegativeBeyondQuarterTurnFromTheta1) {
  const StageModel s = post_fault();
  const EnergyFunction energy(s, *s.sep_delta());
  EXPECT_DOUBLE_EQ(energy.damping(s.theta1), s.D);
  EXPECT_GT(energy.damping(s.theta1 + 0.49 * kPi), 0.0);
  EXPECT_LT(energy.damping(s.theta1 + 0.51 * kPi), 0.0);
  EXPECT_LT(energy.damping(*s.uep_delta()), 0.0);  // negative damping at the UEP
}

TEST(EnergyFunction, PotentialHasItsMinimumAtTheSepAndAMaximumAtTheUep) {
  const StageModel s = post_fault();
  const EnergyFunction energy(s, *s.sep_delta());
  const double sep = *s.sep_delta(), uep = *s.uep_delta(), h = 1e-4;
  EXPECT_EQ(energy.potential(sep), 0.0);
  EXPECT_GT(energy.potential(sep + h), 0.0);
  EXPECT_GT(energy.potential(sep - h), 0.0);
  EXPECT_LT(energy.potential(uep + h), energy.potential(uep));
  EXPECT_LT(energy.potential(uep - h), energy.potential(uep));
}

TEST(EnergyFunction, RejectsANonEquilibrium) {
  const StageModel s = post_fault();
  EXPECT_THROW(EnergyFunction(s, *s.sep_delta() + 0.2), Error);
  const EnergyFunction energy(s, *s.sep_delta());
  EXPECT_THROW(energy.along_path({}), Error);
}

}  // namespace
}  // namespace lyapkit
