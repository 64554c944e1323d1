// Critical level of a polynomial Lyapunov function (SPEC §4). Box rays: no level for a global
// Lyapunov function, and for the GFL Zubov V^(16) a positive, verified level whose sublevel set
// lies inside the exact (TRM) domain. Metric rays: model files of 2, 3 and 6 states.
#include "solvers/level/critical_level.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <random>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/domain/trm.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "symbolic/dynamics.h"
#include "symbolic/model/model_file.h"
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
      critical_level(graded(V), [&A](const Eigen::Vector2d& y) { return Eigen::Vector2d(A * y); });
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
      graded(V),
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
  const CriticalLevelResult r = critical_level(graded(V), f, o);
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
  EXPECT_NEAR(sublevel_area(graded(V), 1.0, o), 6.0 * kPi, 1e-6);
}

TEST(CriticalLevel, SublevelBoundaryOfAnEllipseLiesOnIt) {
  // {x1²/4 + x2²/9 < 1}: every point on x1²/4 + x2²/9 = 1 (bisection to ~1e-15 in r), closed.
  const Polynomial2 V = ellipse();
  CriticalLevelOptions o = around_ellipse();
  o.verify_rays = 64;
  const std::vector<Eigen::Vector2d> b = sublevel_boundary(graded(V), 1.0, o);
  ASSERT_EQ(b.size(), 65u);
  EXPECT_EQ(b.front(), b.back());
  for (const Eigen::Vector2d& x : b) EXPECT_NEAR(x[0] * x[0] / 4 + x[1] * x[1] / 9, 1.0, 1e-12);
  // Where c is never reached the boundary is the search radius: V = x1² < 1 along x2.
  Polynomial2 U(2);
  U.at(2, 0) = 1.0;
  for (const Eigen::Vector2d& x : sublevel_boundary(graded(U), 1.0, o))
    EXPECT_LE(std::abs(x[0]), 1.0 + 1e-12);
  EXPECT_NEAR(sublevel_boundary(graded(U), 1.0, o)[16][1],
              o.omega_max * std::sin(2 * kPi * 16.5 / 64), 1e-12);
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
  const auto p = sublevel_boundary(graded(P), 0.5, o);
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
  EXPECT_THROW(critical_level(graded(V), f, o), Error);
  EXPECT_THROW(critical_level(graded(Polynomial2(1)), f), Error);
}

TEST(CriticalLevel, GflZubovLevelIsPositiveVerifiedAndInsideTheTrmDomain) {
  const GflModel model{Params{}};
  const StageModel& post = model.stage(Stage::kPostFault);
  ZubovOptions zo;
  zo.degree = 16;
  zo.q = {1.0, 0.0, 0.05};
  const ZubovResult zu = zubov(taylor_gfl(post, model.sep_delta(), {15}), zo);
  const CriticalLevelResult r = critical_level(zu.V, post_fault_field(gfl_scenario(model)));
  const Polynomial2 V = dense2(zu.V, "test");
  ASSERT_TRUE(r.c.has_value()) << r.message;
  EXPECT_GT(*r.c, 0.0);
  EXPECT_LT(*r.c, 1.0);  // V^(M) approximates a function with values in [0, 1)
  EXPECT_TRUE(r.verified) << r.message;
  EXPECT_EQ(r.status, CriticalLevelStatus::kOk);
  // The minimiser is a tangency: V̇ = 0 there.
  const Eigen::Vector2d g = V.gradient(r.x_star[0], r.x_star[1]);
  const Eigen::Vector2d fx = post_fault_field(gfl_scenario(model))(r.x_star);
  EXPECT_NEAR(g.dot(fx) / (g.norm() * fx.norm()), 0.0, 1e-6);
  EXPECT_NEAR(V.value(r.x_star[0], r.x_star[1]), *r.c, 1e-9);

  // The batch field (vectorised sin/cos) against the same field point by point through glibc's
  // sin and cos, and two threads against one: the same level to 1e-9.
  const VectorField batch = post_fault_field(gfl_scenario(model));
  const VectorField pointwise = [&batch](const Eigen::Vector2d& x) { return batch(x); };
  CriticalLevelOptions one_thread;
  one_thread.threads = 1;
  const CriticalLevelResult scalar = critical_level(zu.V, pointwise, one_thread);
  ASSERT_TRUE(scalar.c.has_value()) << scalar.message;
  EXPECT_NEAR(*r.c, *scalar.c, 1e-9 * *scalar.c);
  EXPECT_EQ(scalar.status, CriticalLevelStatus::kOk);
  // Per-ray results do not depend on the thread that computed them: bit-identical.
  CriticalLevelOptions three_threads;
  three_threads.threads = 3;
  EXPECT_EQ(*critical_level(zu.V, batch, one_thread).c, *r.c);
  EXPECT_EQ(*critical_level(zu.V, batch, three_threads).c, *r.c);

  // Conservativeness against the exact domain: every sampled point of {V < c} (along rays,
  // up to the first crossing of c) lies inside the TRM domain.
  const StabilityDomain domain = trm(gfl_scenario(model));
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

std::string model_path(const std::string& name) {
  return std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml";
}

using Field = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// Classical RK4, written here so the check does not rely on lyapkit's integrators.
Eigen::VectorXd rk4_step(const Field& f, const Eigen::VectorXd& x, double h) {
  const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                        k4 = f(x + h * k3);
  return x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

// Whether V reaches c on the segment [0, p]: sampled, and each sampled local maximum refined
// by golden section (a ridge of V crosses the segment at a quadratic maximum).
bool reaches(const Polynomial& V, const Eigen::VectorXd& p, double c) {
  constexpr int kSamples = 1000;
  constexpr double kLevelRoundoff = 1e-12;  // V ~ 1 evaluated in double
  const RayPolynomial ray = V.along(p);
  std::vector<double> v(kSamples + 1);
  for (int k = 0; k <= kSamples; ++k) {
    v[k] = ray.value(static_cast<double>(k) / kSamples);
    if (v[k] >= c) return true;
  }
  for (int k = 1; k < kSamples; ++k) {
    if (v[k] < v[k - 1] || v[k] < v[k + 1]) continue;
    double a = (k - 1.0) / kSamples, b = (k + 1.0) / kSamples;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 80; ++it) {
      const double x1 = b - g * (b - a), x2 = a + g * (b - a);
      if (ray.value(x1) > ray.value(x2)) {
        b = x2;
      } else {
        a = x1;
      }
    }
    if (ray.value(0.5 * (a + b)) >= c - kLevelRoundoff) return true;
  }
  return false;
}

ZubovResult zubov_of(const ModelFile& file, int degree, std::vector<double> q,
                     Arithmetic arithmetic) {
  ZubovOptions options;
  options.degree = degree;
  options.q = std::move(q);
  options.arithmetic = arithmetic;
  return zubov(file.taylor({degree - 1}), options);
}

TEST(SphereDirections, AreUnitAndQuasiUniform) {
  for (int n : {2, 3, 4}) {
    const auto u = sphere_directions(n, 4000, 0.0);
    ASSERT_EQ(u.size(), 4000u);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd second = Eigen::MatrixXd::Zero(n, n);
    for (const auto& v : u) {
      EXPECT_NEAR(v.norm(), 1.0, 1e-15);
      mean += v / 4000.0;
      second += v * v.transpose() / 4000.0;
    }
    // Uniform on the sphere: mean 0, second moment I/n. 4000 random directions meet these to
    // about 0.01 (Frobenius, n = 3); the lattices for n = 2, 3 to 1e-5, R_4 to 4e-3.
    constexpr double kQuasiUniform = 5e-3;
    EXPECT_LT(mean.norm(), kQuasiUniform) << n;
    EXPECT_LT((second - Eigen::MatrixXd::Identity(n, n) / n).norm(), kQuasiUniform) << n;
  }
}

// Reversed van der Pol: the region of attraction is bounded by the forward system's limit
// cycle. Every Zubov region {V < c} (star-shaped part) must lie inside it: on the ray to each
// point of the cycle, V reaches c before the cycle.
TEST(CriticalLevelMetricRays, VanDerPolRegionsLieInsideTheLimitCycle) {
  const ModelFile file = ModelFile::load(model_path("vanderpol"));
  const Field forward = [](const Eigen::VectorXd& x) {
    return Eigen::VectorXd(Eigen::Vector2d(x[1], (1 - x[0] * x[0]) * x[1] - x[0]));
  };
  Eigen::VectorXd x = Eigen::Vector2d(2.0, 0.0);
  constexpr double kStep = 1e-3;
  for (int k = 0; k < 40000; ++k) x = rk4_step(forward, x, kStep);  // settle on the cycle
  std::vector<Eigen::VectorXd> cycle;
  for (int k = 0; k < 7000; ++k) {  // a little more than one period (6.66 s)
    x = rk4_step(forward, x, kStep);
    cycle.push_back(x);
  }
  const VectorField f =
      shifted_field(file.stage(Stage::kPostFault), file.scenario().post_fault_equilibrium());
  CriticalLevelOptions options = CriticalLevelOptions::metric_rays();
  options.directions = 720;
  options.verify_directions = 1440;
  for (int degree : {4, 8, 12, 16}) {
    const ZubovResult z = zubov_of(file, degree, {1.0, 0.0, 1.0}, Arithmetic::kExact);
    const CriticalLevelResult level = critical_level(z.V, f, options);
    ASSERT_TRUE(level.c.has_value()) << level.message;
    EXPECT_TRUE(level.verified) << level.message;
    const double c = *level.c;
    for (const auto& p : cycle) {
      ASSERT_TRUE(reaches(z.V, p, c)) << "degree " << degree << ": {V < c} reaches the cycle at ("
                                      << p[0] << ", " << p[1] << ")";
    }
    // The same V on box rays (the 2-state kernel).
    CriticalLevelOptions two;
    two.delta_max = two.omega_max = 4.0;
    const CriticalLevelResult want = critical_level(z.V, f, two);
    ASSERT_TRUE(want.c.has_value());
    constexpr double kSameMinimum = 1e-6;  // both refine the same minimum with NLopt
    EXPECT_NEAR(c, *want.c, kSameMinimum * std::abs(*want.c)) << "degree " << degree;
  }
}

// The 3-state PLL with a low-pass filter: the verified region's points converge to the SEP.
TEST(CriticalLevelMetricRays, ThreeStateRegionConvergesUnderSimulation) {
  const ModelFile file = ModelFile::load(model_path("gfl_pll_lpf"));
  const ZubovResult z = zubov_of(file, 8, {1.0, 0.0, 0.0, 0.05, 0.0, 1.0}, Arithmetic::kDouble);
  const Eigen::VectorXd sep = file.scenario().post_fault_equilibrium();
  const VectorField f = shifted_field(file.stage(Stage::kPostFault), sep);
  CriticalLevelOptions options = CriticalLevelOptions::metric_rays();
  options.directions = 600;
  options.verify_directions = 1200;
  const CriticalLevelResult level = critical_level(z.V, f, options);
  ASSERT_TRUE(level.c.has_value()) << level.message;
  EXPECT_TRUE(level.verified) << level.message;
  EXPECT_NEAR(z.V.value(level.x_star), *level.c, 1e-9 * *level.c);
  EXPECT_NEAR(z.V.gradient(level.x_star).dot(f(level.x_star)), 0.0, 1e-6);
  // Points at 95% of the crossing of c on 12 rays (in the metric, so well spread).
  const Field shifted = [&](const Eigen::VectorXd& x) { return f(x); };
  for (const auto& u : sphere_directions(3, 12, 0.25)) {
    // The first crossing of c along the Euclidean ray u, marched in steps of 1e-3.
    double r = 0.0;
    while (z.V.value(r * u) < *level.c && r < 100.0) r += 1e-3;
    ASSERT_LT(r, 100.0) << "{V < c} unbounded along (" << u.transpose() << ")";
    Eigen::VectorXd x = 0.95 * r * u;
    for (int k = 0; k < 40000; ++k) x = rk4_step(shifted, x, 1e-4);  // 4 s
    EXPECT_LT(x.norm(), 1e-3) << "from direction (" << u.transpose() << ")";
  }
}

// Issue 21 (6 states): the level must not lie above a critical point (V̇ = 0) that a local
// search finds inside its region. Three machines against an infinite bus, V^(4) with the
// default φ; the test's own search: from random starts, Newton onto V̇ = 0 (∇V̇ by central
// differences) and steepest descent of V projected on that surface. Every point it finds with
// V < c must lie outside the region (V ≥ c or V ≤ 0 somewhere on the segment from the SEP, on
// 4000 samples), and it must find the level's own critical point (V = c).
TEST(CriticalLevelMetricRays, SixStateLevelIsNotAboveACriticalPointInItsRegion) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("lyapkit_three_machines_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << R"(name = "three_machines"
description = "three swing equations against an infinite bus"
states = ["d1", "w1", "d2", "w2", "d3", "w3"]
[parameters]
P1 = 0.8
P2 = 0.6
P3 = 0.7
B = 1.5
K = 0.4
D = 0.2
M = 0.15
[dynamics]
d1 = "w1"
w1 = "(P1 - B*sin(d1) - K*sin(d1 - d2) - K*sin(d1 - d3) - D*w1)/M"
d2 = "w2"
w2 = "(P2 - B*sin(d2) - K*sin(d2 - d1) - K*sin(d2 - d3) - D*w2)/M"
d3 = "w3"
w3 = "(P3 - B*sin(d3) - K*sin(d3 - d1) - K*sin(d3 - d2) - D*w3)/M"
[equilibrium]
d1 = 0.5
w1 = 0.0
d2 = 0.4
w2 = 0.0
d3 = 0.45
w3 = 0.0
)";
  const ModelFile file = ModelFile::load(path.string());
  std::filesystem::remove(path);
  const ZubovResult zu = zubov_of(file, 4, default_phi(6), Arithmetic::kExact);
  const FaultScenario& scenario = file.scenario();
  const VectorField f =
      shifted_field(scenario.stage(Stage::kPostFault), scenario.post_fault_equilibrium());
  const CriticalLevelResult r = critical_level(zu.V, f, CriticalLevelOptions::metric_rays());
  ASSERT_TRUE(r.c && r.verified) << r.message;
  const double c = *r.c;
  const Polynomial& V = zu.V;
  const auto vdot = [&](const Eigen::VectorXd& y) { return V.gradient(y).dot(f(y)); };
  const auto vdot_gradient = [&](const Eigen::VectorXd& y) {
    Eigen::VectorXd g(6);
    for (int i = 0; i < 6; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(y[i]));
      Eigen::VectorXd a = y, b = y;
      a[i] += h;
      b[i] -= h;
      g[i] = (vdot(a) - vdot(b)) / (2 * h);
    }
    return g;
  };
  const auto project = [&](Eigen::VectorXd y) {
    for (int it = 0; it < 4; ++it) {
      const Eigen::VectorXd g = vdot_gradient(y);
      y -= vdot(y) / g.squaredNorm() * g;
    }
    return y;
  };
  const auto in_region = [&](const Eigen::VectorXd& y) {
    for (int k = 1; k <= 4000; ++k) {
      const double v = V.value(k / 4000.0 * y);
      if (!(v < c && v > 0)) return false;
    }
    return true;
  };
  std::mt19937_64 rng(6);
  std::normal_distribution<double> normal(0.0, 0.6);
  int found = 0, at_level = 0;
  for (int start = 0; start < 60; ++start) {
    Eigen::VectorXd y(6);
    for (int i = 0; i < 6; ++i) y[i] = normal(rng);
    y = project(y);
    double step = 0.05;
    for (int it = 0; it < 150 && y.allFinite() && step > 1e-12; ++it) {
      const Eigen::VectorXd n = vdot_gradient(y).normalized(), g = V.gradient(y);
      const Eigen::VectorXd d = g - g.dot(n) * n;
      const Eigen::VectorXd next = project(y - step * d);
      if (next.allFinite() && V.value(next) < V.value(y)) {
        y = next;
        step *= 1.5;
      } else {
        step *= 0.5;
      }
    }
    if (!y.allFinite() || y.norm() < 1e-3 ||
        std::abs(vdot(y)) > 1e-9 * V.gradient(y).norm() * f(y).norm())
      continue;
    ++found;
    const double v = V.value(y);
    if (std::abs(v - c) < 1e-6 * c) ++at_level;
    if (v < c * (1 - 1e-9))
      EXPECT_FALSE(in_region(y)) << "V̇ = 0 at V = " << v << " < c = " << c << " inside the region";
  }
  EXPECT_GT(found, 10);
  EXPECT_GE(at_level, 1);
}

TEST(CriticalLevelMetricRays, RejectsInvalidOptions) {
  Polynomial v(2, 2);
  v.at({2, 0}) = 1.0;
  v.at({0, 2}) = 1.0;
  const VectorField f = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(-x); };
  const double nan = std::nan("");
  const std::vector<std::function<void(CriticalLevelOptions&)>> changes = {
      [](auto& o) { o.radius = 0; },
      [&](auto& o) { o.radius = nan; },
      [](auto& o) { o.radius = -1; },
      [](auto& o) { o.radius = INFINITY; },
      [](auto& o) { o.directions = 0; },
      [](auto& o) { o.directions = -5; },
      [](auto& o) { o.verify_directions = 0; },
      [](auto& o) { o.r_min = 0; },
      [&](auto& o) { o.r_min = nan; },
      [](auto& o) { o.radial_growth = 0; },
      [&](auto& o) { o.radial_growth = nan; },
      [](auto& o) { o.radial_resolution = 0; },
      [&](auto& o) { o.radial_resolution = nan; },
      [](auto& o) { o.refine_starts = -1; },
  };
  for (const auto& change : changes) {
    CriticalLevelOptions o = CriticalLevelOptions::metric_rays();
    change(o);
    EXPECT_THROW(critical_level(v, f, o), Error);
  }
  Polynomial indefinite(2, 2);
  indefinite.at({2, 0}) = 1.0;
  indefinite.at({0, 2}) = -1.0;
  EXPECT_THROW(critical_level(indefinite, f, CriticalLevelOptions::metric_rays()), Error);
  EXPECT_THROW(critical_level(v, nullptr, CriticalLevelOptions::metric_rays()), Error);
  EXPECT_THROW(critical_level(Polynomial(2, 1), f, CriticalLevelOptions::metric_rays()), Error);
  // V = |x|² for ẋ = −x: V̇ < 0 everywhere, no finite level.
  const CriticalLevelResult none = critical_level(v, f, CriticalLevelOptions::metric_rays());
  EXPECT_FALSE(none.c.has_value());
  EXPECT_EQ(none.status, CriticalLevelStatus::kNoCriticalPoint);
}

// The four models (the built-in GFL and the model files smib, vanderpol, gfl_pll_lpf) through
// the same entry points: the post-fault field of the scenario and the model's own level search
// (box rays for the built-in's swing form, metric rays for the files).
struct LevelModel {
  const char* name;  // "builtin" or a file in models/
  int degree;
  Arithmetic arithmetic;
};
void PrintTo(const LevelModel& m, std::ostream* out) { *out << m.name; }

class CriticalLevelOfEachModel : public testing::TestWithParam<LevelModel> {
 protected:
  bool builtin() const { return std::string(GetParam().name) == "builtin"; }
  // The model's scenario; a model file's stays loaded in `file_`.
  const FaultScenario& scenario() {
    if (!scenario_) {
      if (builtin()) {
        scenario_ = gfl_scenario(GflModel{Params{}});
      } else {
        file_ = ModelFile::load(model_path(GetParam().name));
        scenario_ = file_->scenario();
      }
    }
    return *scenario_;
  }

 private:
  std::optional<ModelFile> file_;
  std::optional<FaultScenario> scenario_;
};

TEST_P(CriticalLevelOfEachModel, PostFaultFieldIsTheStageAboutItsEquilibrium) {
  const FaultScenario& s = scenario();
  const System& post = s.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = s.post_fault_equilibrium();
  const int n = s.dimension();
  const VectorField f = post_fault_field(s);
  // Points x about the origin, x_j = 0.1·(k − 20)·(j + 1) for k < 41, stored as the batch form
  // wants them (state j of point k at j·count + k).
  constexpr int kCount = 41;
  std::vector<double> x(static_cast<size_t>(n * kCount)), dx(x.size());
  for (int k = 0; k < kCount; ++k)
    for (int j = 0; j < n; ++j) x[static_cast<size_t>(j * kCount + k)] = 0.1 * (k - 20) * (j + 1);
  f(n, kCount, x.data(), dx.data());
  const std::optional<SwingForm> swing = post.swing_form();
  for (int k = 0; k < kCount; ++k) {
    Eigen::VectorXd xk(n);
    for (int j = 0; j < n; ++j) xk[j] = x[static_cast<size_t>(j * kCount + k)];
    const Eigen::VectorXd want = post.rhs(Eigen::VectorXd(xk + sep));
    EXPECT_EQ(f(xk), want) << "point " << k;
    for (int j = 0; j < n; ++j) {
      const double got = dx[static_cast<size_t>(j * kCount + k)];
      if (!swing) {
        EXPECT_EQ(got, want[j]) << "point " << k << ", state " << j;  // point by point
        continue;
      }
      // The swing form's batch: sin and cos within 2 ulp (sincos_batch), then the same
      // products and sums: a few ulp of the terms' scale P_m + P_e + D|ω|.
      const double scale = std::abs(swing->Pm) + swing->Pe + swing->D * std::abs(xk[1]);
      EXPECT_NEAR(got, want[j], 4 * std::numeric_limits<double>::epsilon() * scale)
          << "point " << k << ", state " << j;
    }
  }
}

TEST_P(CriticalLevelOfEachModel, ZubovLevelIsPositiveVerifiedAndATangency) {
  const FaultScenario& s = scenario();
  ZubovLyapunovOptions o;
  o.degree = GetParam().degree;
  o.arithmetic = GetParam().arithmetic;
  EXPECT_EQ(o.level_search(s).geometry, builtin() ? LevelRays::kBox : LevelRays::kMetric);
  const ZubovLyapunov build = build_zubov_lyapunov(s, o, "test");
  const CriticalLevelResult& r = build.level;
  ASSERT_TRUE(r.c.has_value()) << r.message;
  EXPECT_GT(*r.c, 0.0);
  EXPECT_TRUE(r.verified) << r.message;
  EXPECT_EQ(r.status, CriticalLevelStatus::kOk);
  // The minimiser is a tangency of the level set with the field: V = c and V̇ = 0 there.
  const Polynomial& V = build.zu.V;
  const Eigen::VectorXd g = V.gradient(r.x_star), fx = post_fault_field(s)(r.x_star);
  EXPECT_NEAR(g.dot(fx) / (g.norm() * fx.norm()), 0.0, 1e-6);
  EXPECT_NEAR(V.value(r.x_star), *r.c, 1e-9 * *r.c);
}

INSTANTIATE_TEST_SUITE_P(FourModels, CriticalLevelOfEachModel,
                         testing::Values(LevelModel{"builtin", 16, Arithmetic::kExact},
                                         LevelModel{"smib", 8, Arithmetic::kExact},
                                         LevelModel{"vanderpol", 8, Arithmetic::kExact},
                                         LevelModel{"gfl_pll_lpf", 8, Arithmetic::kDouble}),
                         [](const testing::TestParamInfo<LevelModel>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace lyapkit
