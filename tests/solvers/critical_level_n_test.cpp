#include "solvers/critical_level_n.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "lib/error.h"
#include "symbolic/model_file.h"
#include "symbolic/zubov_n.h"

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

ZubovNResult zubov_of(const ModelFile& file, int degree, std::vector<double> q,
                      Arithmetic arithmetic) {
  ZubovNOptions options;
  options.degree = degree;
  options.q = std::move(q);
  options.arithmetic = arithmetic;
  return zubov_n(file.taylor({degree - 1}), options);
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
    const ZubovNResult z = zubov_of(file, degree, {1.0, 0.0, 1.0}, Arithmetic::kExact);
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
  const ZubovNResult z = zubov_of(file, 8, {1.0, 0.0, 0.0, 0.05, 0.0, 1.0}, Arithmetic::kDouble);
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
