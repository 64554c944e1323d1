#include "solvers/level/critical_level_n.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "lib/error.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/zubov_lyapunov_n.h"
#include "symbolic/model/model_file.h"
#include "symbolic/zubov.h"

namespace lyapkit {
namespace {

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
bool reaches(const PolynomialN& V, const Eigen::VectorXd& p, double c) {
  constexpr int kSamples = 1000;
  constexpr double kLevelRoundoff = 1e-12;  // V ~ 1 evaluated in double
  const RayPolynomialN ray = V.along(p);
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
TEST(CriticalLevelN, VanDerPolRegionsLieInsideTheLimitCycle) {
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
  const VectorFieldN f =
      shifted_field(file.stage(Stage::kPostFault), file.scenario().post_fault_equilibrium());
  CriticalLevelNOptions options;
  options.directions = 720;
  options.verify_directions = 1440;
  for (int degree : {4, 8, 12, 16}) {
    const ZubovResult z = zubov_of(file, degree, {1.0, 0.0, 1.0}, Arithmetic::kExact);
    const CriticalLevelNResult level = critical_level_n(z.V, f, options);
    ASSERT_TRUE(level.c.has_value()) << level.message;
    EXPECT_TRUE(level.verified) << level.message;
    const double c = *level.c;
    for (const auto& p : cycle) {
      ASSERT_TRUE(reaches(z.V, p, c)) << "degree " << degree << ": {V < c} reaches the cycle at ("
                                      << p[0] << ", " << p[1] << ")";
    }
    // The same V through the 2-state critical level.
    Polynomial2 v2(degree);
    for (const auto& t : z.V.terms()) v2.at(t.alpha[0], t.alpha[1]) = t.value;
    CriticalLevelOptions two;
    two.delta_max = two.omega_max = 4.0;
    const auto f2 = [&](const Eigen::Vector2d& y) {
      return Eigen::Vector2d(f(Eigen::VectorXd(y)));
    };
    const CriticalLevelResult want = critical_level(v2, f2, two);
    ASSERT_TRUE(want.c.has_value());
    constexpr double kSameMinimum = 1e-6;  // both refine the same minimum with NLopt
    EXPECT_NEAR(c, *want.c, kSameMinimum * std::abs(*want.c)) << "degree " << degree;
  }
}

// The 3-state PLL with a low-pass filter: the verified region's points converge to the SEP.
TEST(CriticalLevelN, ThreeStateRegionConvergesUnderSimulation) {
  const ModelFile file = ModelFile::load(model_path("gfl_pll_lpf"));
  const ZubovResult z = zubov_of(file, 8, {1.0, 0.0, 0.0, 0.05, 0.0, 1.0}, Arithmetic::kDouble);
  const Eigen::VectorXd sep = file.scenario().post_fault_equilibrium();
  const VectorFieldN f = shifted_field(file.stage(Stage::kPostFault), sep);
  CriticalLevelNOptions options;
  options.directions = 600;
  options.verify_directions = 1200;
  const CriticalLevelNResult level = critical_level_n(z.V, f, options);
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
TEST(CriticalLevelN, SixStateLevelIsNotAboveACriticalPointInItsRegion) {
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
  const VectorFieldN f =
      shifted_field(scenario.stage(Stage::kPostFault), scenario.post_fault_equilibrium());
  const CriticalLevelNResult r = critical_level_n(zu.V, f);
  ASSERT_TRUE(r.c && r.verified) << r.message;
  const double c = *r.c;
  const PolynomialN& V = zu.V;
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

TEST(CriticalLevelN, RejectsInvalidOptions) {
  PolynomialN v(2, 2);
  v.at({2, 0}) = 1.0;
  v.at({0, 2}) = 1.0;
  const VectorFieldN f = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(-x); };
  const double nan = std::nan("");
  const std::vector<std::function<void(CriticalLevelNOptions&)>> changes = {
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
    CriticalLevelNOptions o;
    change(o);
    EXPECT_THROW(critical_level_n(v, f, o), Error);
  }
  PolynomialN indefinite(2, 2);
  indefinite.at({2, 0}) = 1.0;
  indefinite.at({0, 2}) = -1.0;
  EXPECT_THROW(critical_level_n(indefinite, f), Error);
  EXPECT_THROW(critical_level_n(v, nullptr), Error);
  EXPECT_THROW(critical_level_n(PolynomialN(2, 1), f), Error);
  // V = |x|² for ẋ = −x: V̇ < 0 everywhere, no finite level.
  const CriticalLevelNResult none = critical_level_n(v, f);
  EXPECT_FALSE(none.c.has_value());
  EXPECT_EQ(none.status, CriticalLevelStatus::kNoCriticalPoint);
}

}  // namespace
}  // namespace lyapkit
