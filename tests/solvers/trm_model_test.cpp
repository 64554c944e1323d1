// TRM of 2-state model files (SPEC §2, §8): the smib swing equation's boundary is the stable
// manifolds of its UEPs, the reversed van der Pol oscillator's is the forward limit cycle, and
// models/gfl.toml gives the built-in model's domain. Each is checked against the test's own
// integration (fixed-step RK4 of the equations typed in here) or against the built-in.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "lib/gfl/gfl_system.h"
#include "lib/gfl/model.h"
#include "solvers/domain/omega_cr.h"
#include "solvers/domain/trm.h"
#include "symbolic/model/model_file.h"
#include "tests/expect_error.h"
#include "tests/traced_membership.h"
#include "tests/vanderpol_cycle.h"

namespace lyapkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

ModelFile shipped(const std::string& name) {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
}

// models/smib.toml's post-fault dynamics, typed in: M δ'' = Pm − Pmax sin δ − D δ'.
constexpr double kPm = 0.9, kPmax = 2.0, kD = 0.15, kM = 0.1;
Vec2 smib_field(const Vec2& x) { return {x[1], (kPm - kPmax * std::sin(x[0]) - kD * x[1]) / kM}; }

// Classical RK4 with step h for time t (t ≥ 0) of the field f (sign −1: reversed).
template <class F>
Vec2 rk4(F&& f, Vec2 x, double t, double h) {
  const int n = static_cast<int>(std::ceil(t / h));
  const double dt = n > 0 ? t / n : 0;
  for (int k = 0; k < n; ++k) {
    const Vec2 k1 = f(x), k2 = f(Vec2(x + dt / 2 * k1)), k3 = f(Vec2(x + dt / 2 * k2)),
               k4 = f(Vec2(x + dt * k3));
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

// Whether x settles on the SEP δ_s itself (not δ_s + 2πk) within 20 s of RK4.
bool smib_settles(const Vec2& x0) {
  const Vec2 x = rk4(smib_field, x0, 20.0, 1e-3);  // |λ h| < 0.01 at the SEP and UEP
  return std::abs(x[0] - std::asin(kPm / kPmax)) < 0.05 && std::abs(x[1]) < 0.05;
}

TEST(TrmModel, SmibBoundaryIsTheStableManifoldsOfTheUeps) {
  const ModelFile file = shipped("smib");
  const StabilityDomain domain = trm(file.scenario());
  ASSERT_TRUE(domain.period());
  EXPECT_NEAR(*domain.period(), 2 * kPi, 1e-15);
  // One saddle per period: δ_u = π − asin(Pm/Pmax), ω = 0.
  const double delta_s = std::asin(kPm / kPmax), delta_u = kPi - delta_s;
  EXPECT_NEAR(domain.sep()[0], delta_s, 1e-12);
  ASSERT_EQ(domain.ueps().size(), 1u);
  EXPECT_NEAR(domain.ueps()[0][0], delta_u, 1e-10);
  EXPECT_NEAR(domain.ueps()[0][1], 0.0, 1e-10);
  ASSERT_EQ(domain.boundary().size(), 4u);  // both branches of δ_u and δ_u − 2π
  for (const ManifoldBranch& b : domain.boundary()) {
    const Vec2 uep(delta_u + 2 * kPi * b.uep_shift, 0.0);
    EXPECT_LT((b.points.front() - uep).norm(), 1e-10);
    // A point of the stable manifold at reversed time t comes back to the UEP in forward time t.
    for (size_t k = 1; k < b.points.size(); k += b.points.size() / 7) {
      const double t = b.times[k];
      if (!(t > 0.3 && t < 1.5)) continue;
      const Vec2 back = rk4(smib_field, b.points[k], t, 1e-4);
      EXPECT_LT((back - uep).norm(), 1e-4) << "branch " << b.side << " at t = " << t;
    }
  }
}

TEST(TrmModel, SmibMembershipAgreesWithTheTestsSimulation) {
  const ModelFile file = shipped("smib");
  const StabilityDomain domain = trm(file.scenario());
  std::mt19937 rng(20261217);
  const double delta_s = domain.sep()[0];
  std::uniform_real_distribution<double> delta(delta_s - 2 * kPi, delta_s + 2 * kPi),
      omega(-15.0, 15.0);
  constexpr double kMargin = 0.05;  // (rad, rad/s / 10) from every traced point: tracing error
  const int inside = test::expect_membership_away_from_curves(domain, rng, delta, omega, 300,
                                                              kMargin, false, smib_settles);
  EXPECT_GT(inside, 20);  // both sides are probed
  EXPECT_LT(inside, 280);
  // A periodic first state: the LOS/ω_cr analysis applies.
  const LineLos line = line_los(domain, -10.0);
  EXPECT_GE(line.fraction, 0.0);
  EXPECT_LE(line.fraction, 1.0);
}

TEST(TrmModel, VanDerPolBoundaryIsTheForwardLimitCycle) {
  const ModelFile file = shipped("vanderpol");
  const StabilityDomain domain = trm(file.scenario());
  EXPECT_FALSE(domain.period());
  EXPECT_TRUE(domain.ueps().empty());
  EXPECT_TRUE(domain.boundary().empty());
  ASSERT_EQ(domain.orbits().size(), 1u);
  const PeriodicOrbit& orbit = domain.orbits()[0];
  EXPECT_EQ(orbit.sign, 0);  // closed about the SEP
  const std::vector<Eigen::Vector2d> cycle = test::limit_cycle();
  // The test's cycle is sampled every 1e-3 s (|ẋ| ≤ 3.5): within 2e-3 of any point on it.
  constexpr double kOnCycle = 3e-3;
  for (const Vec2& p : orbit.points)
    EXPECT_LT(test::distance_to(cycle, p), kOnCycle) << p.transpose();
  // Area of A = the cycle's inside (the box holds it).
  constexpr double kAreaTolerance = 1e-3;  // relative: the polygon's chord error and the refinement
  EXPECT_NEAR(domain.area(), test::polygon_area(cycle), kAreaTolerance * test::polygon_area(cycle));
  // Membership is the cycle's inside.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  int checked = 0, inside = 0;
  while (checked < 300) {
    const Vec2 x(u(rng), u(rng));
    if (test::distance_to(cycle, x) < 0.02) continue;
    ++checked;
    const bool in = domain.contains(x);
    inside += in;
    EXPECT_EQ(in, test::inside_polygon(cycle, x)) << x.transpose();
  }
  EXPECT_GT(inside, 50);
  EXPECT_LT(inside, 250);
  // No periodic state: no LOS/ω_cr analysis.
  test::expect_error([&] { omega_cr(domain); }, "periodic");
}

TEST(TrmModel, GflFileGivesTheBuiltInDomain) {
  constexpr double kFileTolerance = 1e-9;  // SPEC §8 models/gfl.toml: the built-in's numbers
  const ModelFile file = shipped("gfl");
  const StabilityDomain from_file = trm(file.scenario());
  const StabilityDomain built_in = trm(gfl_scenario(GflModel(Params{})));
  EXPECT_NEAR(from_file.sep()[0], built_in.sep()[0], kFileTolerance);
  ASSERT_EQ(from_file.ueps().size(), 1u);
  EXPECT_NEAR(from_file.ueps()[0][0], built_in.ueps()[0][0], kFileTolerance);
  ASSERT_EQ(from_file.boundary().size(), built_in.boundary().size());
  EXPECT_NEAR(from_file.area(), built_in.area(), kFileTolerance * built_in.area());
  const OmegaCrResult a = omega_cr(from_file), b = omega_cr(built_in);
  ASSERT_EQ(a.practical.has_value(), b.practical.has_value());
  if (a.practical) {
    EXPECT_NEAR(*a.practical, *b.practical, kFileTolerance);
  }
  ASSERT_EQ(a.strict.has_value(), b.strict.has_value());
  if (a.strict) {
    EXPECT_NEAR(*a.strict, *b.strict, kFileTolerance);
  }
  ASSERT_EQ(a.lines.size(), b.lines.size());
  for (size_t k = 0; k < a.lines.size(); ++k)
    EXPECT_NEAR(a.lines[k].fraction, b.lines[k].fraction, kFileTolerance) << a.lines[k].omega;
}

TEST(TrmModel, RefusesModelsItDoesNotApplyTo) {
  test::expect_error([] { trm(shipped("gfl_pll_lpf").scenario()); }, "2-state");
  TrmOptions above;
  above.omega_lo = 1;  // the box misses the SEP's ω = 0
  above.omega_hi = 2;
  test::expect_error([&] { trm(shipped("smib").scenario(), above); }, "omega_lo");
}

}  // namespace
}  // namespace lyapkit
