#include "solvers/domain/reference_domain.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "symbolic/model/model_file.h"
#include "tests/expect_error.h"
#include "tests/vanderpol_cycle.h"

namespace lyapkit {
namespace {

using test::distance_to;
using test::inside_polygon;
using test::limit_cycle;

const double kNan = std::numeric_limits<double>::quiet_NaN();

ModelFile shipped(const std::string& name) {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
}

// Points this close to the cycle are left out: the reversed flow leaves it slowly, and the
// classification's capture and divergence tests are far from it.
constexpr double kBoundaryBand = 0.05;

TEST(ReferenceDomain, VanDerPolSampleSettlesExactlyInsideTheLimitCycle) {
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

TEST(ReferenceDomain, DefaultBoxIsOnePeriodAlongThePeriodicState) {
  const ModelFile m = shipped("gfl_pll_lpf");
  const std::vector<double> w =
      default_half_widths(m.stage(Stage::kPostFault), m.scenario().post_fault_equilibrium());
  ASSERT_EQ(w.size(), 3u);
  EXPECT_DOUBLE_EQ(w[0], *m.stage(Stage::kPostFault).states()[0].period);
  EXPECT_GT(w[1], 0.0);
  EXPECT_GT(w[2], 0.0);
}

TEST(ReferenceDomain, RejectsBadOptions) {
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
