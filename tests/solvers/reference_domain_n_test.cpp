#include "solvers/reference_domain_n.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "symbolic/model_file.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

ModelFile shipped(const std::string& name) {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
}

// The limit cycle of the forward van der Pol system x1' = x2, x2' = −x1 + (1 − x1²) x2 (μ = 1),
// by RK4: 60 s from (2, 0) onto the cycle, then one lap sampled every step. Reversed in time
// (models/vanderpol.toml) the cycle bounds the origin's region of attraction exactly.
std::vector<Eigen::Vector2d> limit_cycle() {
  const double h = 1e-3;
  auto f = [](const Eigen::Vector2d& x) {
    return Eigen::Vector2d(x[1], -x[0] + (1 - x[0] * x[0]) * x[1]);
  };
  auto step = [&](const Eigen::Vector2d& x) {
    const Eigen::Vector2d k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2),
                          k4 = f(x + h * k3);
    return Eigen::Vector2d(x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
  };
  Eigen::Vector2d x(2.0, 0.0);
  for (int k = 0; k < 60000; ++k) x = step(x);
  std::vector<Eigen::Vector2d> lap;
  for (int k = 0; k < 7000; ++k) lap.push_back(x = step(x));  // period 6.66 s
  return lap;
}

bool inside_polygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i][1] > p[1]) != (poly[j][1] > p[1]) &&
        p[0] < (poly[j][0] - poly[i][0]) * (p[1] - poly[i][1]) / (poly[j][1] - poly[i][1]) +
                   poly[i][0])
      in = !in;
  return in;
}

double distance_to(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  double d = HUGE_VAL;
  for (const auto& q : poly) d = std::min(d, (q - p).norm());
  return d;
}

// Points this close to the cycle are left out: the reversed flow leaves it slowly, and the
// classification's capture and divergence tests are far from it.
constexpr double kBoundaryBand = 0.05;

TEST(ReferenceDomainN, VanDerPolSampleSettlesExactlyInsideTheLimitCycle) {
  const ModelFile m = shipped("vanderpol");
  DomainSampleOptions options;
  options.half_widths = {2.5, 3.0};
  options.count = 300;
  const DomainSample d =
      sample_reference_domain(m.stage(Stage::kPostFault), Eigen::Vector2d::Zero(), options);
  ASSERT_EQ(d.points.size(), 300u);
  EXPECT_EQ(d.count, 300);
  EXPECT_DOUBLE_EQ(d.box_volume(), 5.0 * 6.0);
  const std::vector<Eigen::Vector2d> cycle = limit_cycle();
  int checked = 0, settled = 0;
  for (size_t j = 0; j < d.points.size(); ++j) {
    const Eigen::Vector2d p = d.points[j];
    EXPECT_LE(std::abs(p[0]), 2.5);
    EXPECT_LE(std::abs(p[1]), 3.0);
    settled += d.settled[j];
    if (distance_to(cycle, p) < kBoundaryBand) continue;
    ++checked;
    EXPECT_EQ(d.settled[j] != 0, inside_polygon(cycle, p)) << p.transpose();
  }
  EXPECT_GT(checked, 250);
  EXPECT_EQ(d.settled_count, settled);
  EXPECT_GT(settled, 0);
  EXPECT_LT(settled, 300);
  EXPECT_NE(d.method.find("300 Halton points"), std::string::npos) << d.method;

  // Coverage: a disk well inside the cycle holds only settled points; its share is theirs.
  const auto disk = [](double r) {
    return [r](const Eigen::VectorXd& x) { return x.norm() <= r; };
  };
  int in_disk = 0;
  for (size_t j = 0; j < d.points.size(); ++j) in_disk += d.settled[j] && d.points[j].norm() <= 1.0;
  const Coverage inner = sample_coverage(d, disk(1.0));
  ASSERT_TRUE(inner.value) << inner.note;
  EXPECT_DOUBLE_EQ(*inner.value, static_cast<double>(in_disk) / d.settled_count);
  EXPECT_NE(inner.note.find("Halton"), std::string::npos) << inner.note;
  // A disk reaching past the cycle (its x2 extent is 2.67) holds points that diverge.
  const Coverage outer = sample_coverage(d, disk(2.9));
  EXPECT_FALSE(outer.value);
  EXPECT_NE(outer.note.find("do not settle"), std::string::npos) << outer.note;
}

TEST(ReferenceDomainN, DefaultBoxIsOnePeriodAlongThePeriodicState) {
  const ModelFile m = shipped("gfl_pll_lpf");
  const std::vector<double> w =
      default_half_widths(m.stage(Stage::kPostFault), m.scenario().post_fault_equilibrium());
  ASSERT_EQ(w.size(), 3u);
  EXPECT_DOUBLE_EQ(w[0], *m.stage(Stage::kPostFault).states()[0].period);
  EXPECT_GT(w[1], 0.0);
  EXPECT_GT(w[2], 0.0);
}

TEST(ReferenceDomainN, RejectsBadOptions) {
  const ModelFile m = shipped("smib");
  const System& post = m.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = m.scenario().post_fault_equilibrium();
  for (int bad : {0, -1, kMaxDomainSamples + 1}) {
    DomainSampleOptions o;
    o.count = bad;
    test::expect_error([&] { sample_reference_domain(post, sep, o); }, "count");
  }
  for (double bad : {0.0, -1.0, kNan}) {
    DomainSampleOptions o;
    o.count = 4;
    o.half_widths = {1.0, bad};
    test::expect_error([&] { sample_reference_domain(post, sep, o); }, "half_widths");
    o.half_widths = {};
    o.classify.t_max = bad;
    test::expect_error([&] { sample_reference_domain(post, sep, o); }, "classify.t_max");
    o.classify = {};
    o.classify.ode.max_step = bad;
    test::expect_error([&] { sample_reference_domain(post, sep, o); }, "ode.max_step");
  }
  DomainSampleOptions o;
  o.half_widths = {1.0, 1.0, 1.0};
  test::expect_error([&] { sample_reference_domain(post, sep, o); }, "one number per state");
  o.half_widths = {};
  o.count = 4;
  test::expect_error([&] { sample_reference_domain(post, Eigen::Vector3d::Zero(), o); },
                     "2 states");
  const DomainSample d = sample_reference_domain(post, sep, o);
  test::expect_error([&] { sample_coverage(d, {}); }, "no region");
}

}  // namespace
}  // namespace lyapkit
