// Critical level of a polynomial Lyapunov function (SPEC §4): no level for a global Lyapunov
// function, and for the GFL Zubov V^(16) a positive, verified level whose sublevel set lies
// inside the exact (TRM) domain.
#include "solvers/level/critical_level.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>

#include "lib/error.h"
#include "lib/poly/two_variable.h"
#include "solvers/domain/trm.h"
#include "symbolic/zubov.h"

namespace lyapkit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// V = xᵀPx with AᵀP + PA = −I for a stable linear A.
Polynomial2 lyapunov_quadratic(const Eigen::Matrix2d& A) {
  // Unknowns p11, p12, p22 of the 3×3 linear system of AᵀP + PA = −I.
  Eigen::Matrix3d M;
  M << 2 * A(0, 0), 2 * A(1, 0), 0,         // (1,1)
      A(0, 1), A(0, 0) + A(1, 1), A(1, 0),  // (1,2)
      0, 2 * A(0, 1), 2 * A(1, 1);          // (2,2)
  const Eigen::Vector3d p = M.fullPivLu().solve(Eigen::Vector3d(-1, 0, -1));
  Polynomial2 V(2);
  V.at(2, 0) = p[0];
  V.at(1, 1) = 2 * p[1];
  V.at(0, 2) = p[2];
  return V;
}

TEST(CriticalLevel, GlobalLyapunovFunctionOfLinearSystemHasNoLevel) {
  Eigen::Matrix2d A;
  A << 0, 1, -2, -0.5;
  const Polynomial2 V = lyapunov_quadratic(A);
  // V̇ = −|x|² exactly: check the construction first.
  const Eigen::Vector2d x(0.3, -0.7);
  EXPECT_NEAR(V.gradient(x[0], x[1]).dot(A * x), -x.squaredNorm(), 1e-12);
  const CriticalLevelResult r =
      critical_level(V, [&A](const Eigen::Vector2d& y) { return Eigen::Vector2d(A * y); });
  EXPECT_EQ(r.status, CriticalLevelStatus::kNoCriticalPoint);
  EXPECT_FALSE(r.c.has_value());
  EXPECT_FALSE(r.verified);
  EXPECT_NE(r.message.find("no finite critical level"), std::string::npos) << r.message;
}

TEST(CriticalLevel, QuadraticVOfNonlinearSystemFindsTheTangency) {
  // ẋ1 = −x1 + x1³·k, ẋ2 = −x2 with V = x1² + x2²: V̇ = −2x1²(1 − k x1²) − 2x2², zero first at
  // x1² = 1/k on the x1 axis, so c = 1/k.
  constexpr double k = 4.0;
  Polynomial2 V(2);
  V.at(2, 0) = 1;
  V.at(0, 2) = 1;
  CriticalLevelOptions o;
  o.delta_max = 2.0;
  o.omega_max = 2.0;
  const CriticalLevelResult r = critical_level(
      V,
      [](const Eigen::Vector2d& y) {
        return Eigen::Vector2d(-y[0] + k * y[0] * y[0] * y[0], -y[1]);
      },
      o);
  ASSERT_TRUE(r.c.has_value()) << r.message;
  EXPECT_NEAR(*r.c, 1.0 / k, 1e-9);
  EXPECT_NEAR(std::abs(r.x_star[0]), 0.5, 1e-6);
  EXPECT_NEAR(r.x_star[1], 0.0, 1e-6);
  EXPECT_TRUE(r.verified) << r.message;
}

TEST(CriticalLevel, ThinSliverBetweenSearchRaysIsFound) {
  // V = |x|²; ẋ = −x + x1³ e1 gives c = 1 on the x1 axis (a search ray), and a wedge of
  // angular half-width ~0.02 rad at θ0 = π/8, midway between two of the 8 search rays, where
  // V̇ ≥ 0 from r = 0.5 on: the true level is 0.25. Coarse sampling would report 1.
  Polynomial2 V(2);
  V.at(2, 0) = 1;
  V.at(0, 2) = 1;
  constexpr double kTheta0 = kPi / 8;
  const VectorField f = [](const Eigen::Vector2d& y) {
    const double d = std::remainder(std::atan2(y[1], y[0]) - kTheta0, 2 * kPi) / 0.02;
    const double wedge = y.norm() >= 0.5 ? 2.0 * std::exp(-d * d) : 0.0;
    return Eigen::Vector2d(y * (-1.0 + wedge) + Eigen::Vector2d(y[0] * y[0] * y[0], 0));
  };
  CriticalLevelOptions o;
  o.delta_max = 2.0;
  o.omega_max = 2.0;
  o.rays = 8;
  o.verify_rays = 1440;
  const CriticalLevelResult r = critical_level(V, f, o);
  ASSERT_TRUE(r.c.has_value()) << r.message;
  EXPECT_NEAR(*r.c, 0.25, 1e-6) << r.message;
  EXPECT_TRUE(r.verified) << r.message;
}

// V = x1²/4 + x2²/9, whose {V < 1} is the ellipse of half-axes 2 and 3, and options that
// search it on |δ|, |ω| ≤ 5.
Polynomial2 ellipse() {
  Polynomial2 V(2);
  V.at(2, 0) = 0.25;
  V.at(0, 2) = 1.0 / 9.0;
  return V;
}
CriticalLevelOptions around_ellipse() {
  CriticalLevelOptions o;
  o.delta_max = 5.0;
  o.omega_max = 5.0;
  return o;
}

TEST(CriticalLevel, SublevelAreaOfAnEllipseIsPiAb) {
  // {x1²/4 + x2²/9 < 1} has area π·2·3; ray quadrature of the exact r_c is accurate to ~1e-9.
  const Polynomial2 V = ellipse();
  const CriticalLevelOptions o = around_ellipse();
  EXPECT_NEAR(sublevel_area(V, 1.0, o), 6.0 * kPi, 1e-6);
}

TEST(CriticalLevel, SublevelBoundaryOfAnEllipseLiesOnIt) {
  // {x1²/4 + x2²/9 < 1}: every point on x1²/4 + x2²/9 = 1 (bisection to ~1e-15 in r), closed.
  const Polynomial2 V = ellipse();
  CriticalLevelOptions o = around_ellipse();
  o.verify_rays = 64;
  const std::vector<Eigen::Vector2d> b = sublevel_boundary(V, 1.0, o);
  ASSERT_EQ(b.size(), 65u);
  EXPECT_EQ(b.front(), b.back());
  for (const Eigen::Vector2d& x : b) EXPECT_NEAR(x[0] * x[0] / 4 + x[1] * x[1] / 9, 1.0, 1e-12);
  // Where c is never reached the boundary is the search radius: V = x1² < 1 along x2.
  Polynomial2 U(2);
  U.at(2, 0) = 1.0;
  for (const Eigen::Vector2d& x : sublevel_boundary(U, 1.0, o))
    EXPECT_LE(std::abs(x[0]), 1.0 + 1e-12);
  EXPECT_NEAR(sublevel_boundary(U, 1.0, o)[16][1], o.omega_max * std::sin(2 * kPi * 16.5 / 64),
              1e-12);
}

TEST(CriticalLevel, SublevelBoundaryOfAnyFunctionLiesOnItsLevel) {
  // V = exp(x1² + x2²/100) − 1, not a polynomial: {V < c} is the ellipse
  // x1² + x2²/100 < ln(1 + c), which every boundary point must lie on (the bisection's 60
  // halvings of r leave ~1e-15 relative), closed.
  const std::function<double(const Eigen::Vector2d&)> V = [](const Eigen::Vector2d& x) {
    return std::exp(x[0] * x[0] + x[1] * x[1] / 100) - 1;
  };
  CriticalLevelOptions o;
  o.verify_rays = 90;
  const double c = 2.0;
  const std::vector<Eigen::Vector2d> b = sublevel_boundary(V, c, o);
  ASSERT_EQ(b.size(), 91u);
  EXPECT_EQ(b.front(), b.back());
  for (const Eigen::Vector2d& x : b)
    EXPECT_NEAR(x[0] * x[0] + x[1] * x[1] / 100, std::log(1 + c), 1e-12);
  // A polynomial given as a function: the polynomial version's points (same rays, same march).
  Polynomial2 P(4);
  P.at(2, 0) = 1.0;
  P.at(0, 2) = 0.01;
  P.at(4, 0) = -0.1;
  P.at(1, 1) = 0.05;
  const auto p = sublevel_boundary(P, 0.5, o);
  const auto q =
      sublevel_boundary([&P](const Eigen::Vector2d& x) { return P.value(x[0], x[1]); }, 0.5, o);
  ASSERT_EQ(p.size(), q.size());
  for (size_t k = 0; k < p.size(); ++k) EXPECT_LT((p[k] - q[k]).norm(), 1e-12) << k;
  // Bad options and a missing function are refused, naming the function.
  o.rays = 1;
  EXPECT_THROW(sublevel_boundary(V, c, o), Error);
  EXPECT_THROW(sublevel_boundary(std::function<double(const Eigen::Vector2d&)>(), c), Error);
}

TEST(CriticalLevel, RejectsBadOptions) {
  Polynomial2 V(2);
  V.at(2, 0) = 1;
  V.at(0, 2) = 1;
  const VectorField f = [](const Eigen::Vector2d& y) { return Eigen::Vector2d(-y); };
  CriticalLevelOptions o;
  o.r_min = 2.0;
  EXPECT_THROW(critical_level(V, f, o), Error);
  EXPECT_THROW(critical_level(Polynomial2(1), f), Error);
}

TEST(CriticalLevel, GflZubovLevelIsPositiveVerifiedAndInsideTheTrmDomain) {
  const GflModel model{Params{}};
  const StageModel& post = model.stage(Stage::kPostFault);
  ZubovOptions zo;
  zo.degree = 16;
  zo.q = {1.0, 0.0, 0.05};
  const Polynomial2 V = dense2(zubov(taylor_gfl_n(post, model.sep_delta(), {15}), zo).V, "test");
  const CriticalLevelResult r = critical_level(V, post_fault_field(model));
  ASSERT_TRUE(r.c.has_value()) << r.message;
  EXPECT_GT(*r.c, 0.0);
  EXPECT_LT(*r.c, 1.0);  // V^(M) approximates a function with values in [0, 1)
  EXPECT_TRUE(r.verified) << r.message;
  EXPECT_EQ(r.status, CriticalLevelStatus::kOk);
  // The minimiser is a tangency: V̇ = 0 there.
  const Eigen::Vector2d g = V.gradient(r.x_star[0], r.x_star[1]);
  const Eigen::Vector2d fx = post_fault_field(model)(r.x_star);
  EXPECT_NEAR(g.dot(fx) / (g.norm() * fx.norm()), 0.0, 1e-6);
  EXPECT_NEAR(V.value(r.x_star[0], r.x_star[1]), *r.c, 1e-9);

  // The batch field (vectorised sin/cos) against the same field point by point through glibc's
  // sin and cos, and two threads against one: the same level to 1e-9.
  const VectorField batch = post_fault_field(model);
  const VectorField pointwise = [&batch](const Eigen::Vector2d& x) { return batch(x); };
  CriticalLevelOptions one_thread;
  one_thread.threads = 1;
  const CriticalLevelResult scalar = critical_level(V, pointwise, one_thread);
  ASSERT_TRUE(scalar.c.has_value()) << scalar.message;
  EXPECT_NEAR(*r.c, *scalar.c, 1e-9 * *scalar.c);
  EXPECT_EQ(scalar.status, CriticalLevelStatus::kOk);
  // Per-ray results do not depend on the thread that computed them: bit-identical.
  CriticalLevelOptions three_threads;
  three_threads.threads = 3;
  EXPECT_EQ(*critical_level(V, batch, one_thread).c, *r.c);
  EXPECT_EQ(*critical_level(V, batch, three_threads).c, *r.c);

  // Conservativeness against the exact domain: every sampled point of {V < c} (along rays,
  // up to the first crossing of c) lies inside the TRM domain.
  const StabilityDomain domain = trm(model);
  int checked = 0;
  for (int k = 0; k < 360; ++k) {
    const double theta = 2 * kPi * (k + 0.25) / 360;
    const Eigen::Vector2d u(2 * kPi * std::cos(theta), 60 * std::sin(theta));
    for (double s = 1e-3; s <= 1.0; s *= 1.01) {
      const Eigen::Vector2d x = s * u;
      if (V.value(x[0], x[1]) >= *r.c) break;
      ASSERT_TRUE(domain.contains(Vec2(x[0] + model.sep_delta(), x[1])))
          << "point (" << x[0] << ", " << x[1] << ") of {V < c} outside the TRM domain";
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
}

}  // namespace
}  // namespace lyapkit
