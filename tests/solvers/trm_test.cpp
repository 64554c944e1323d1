// TRM stability domain (SPEC §2): boundary curves, membership against direct simulation, area.
#include "solvers/domain/trm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lib/gfl/gfl_system.h"
#include "lib/units.h"
#include "solvers/flow/classify.h"
#include "tests/flow_fixtures.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

using test::model_with_xc;

// Distance in (δ [rad], ω / 10 [rad/s]) from x to the nearest traced boundary point.
double distance_to_boundary(const StabilityDomain& domain, const Vec2& x) {
  double best = INFINITY;
  for (const auto& b : domain.boundary())
    for (const Vec2& p : b.points)
      best = std::min(best, std::hypot(p[0] - x[0], (p[1] - x[1]) / 10.0));
  return best;
}

bool settles_on_original_sep(const GflModel& model, const Vec2& x) {
  const Outcome o = test::classify_post_fault(model, x);
  return o.settled && o.sep_index == 0;
}

class TrmGridStrength : public ::testing::TestWithParam<double> {};

TEST_P(TrmGridStrength, BoundaryCurvesRunFromTheNeighbouringUepsToTheBox) {
  const GflModel model = model_with_xc(GetParam());
  const StabilityDomain domain = trm(gfl_scenario(model));
  ASSERT_EQ(domain.boundary().size(), 4u);  // both branches of δ_u and δ_u − 2π
  const Box& box = domain.trace_box();
  for (const auto& b : domain.boundary()) {
    const double uep = model.uep_delta() + 2 * kPi * b.uep_shift;
    EXPECT_TRUE(b.uep_shift == 0 || b.uep_shift == -1);
    EXPECT_NEAR(b.points.front()[0], uep, 1e-12);
    EXPECT_EQ(b.end, ManifoldBranch::End::kBox);
    const Vec2 end = b.points.back();
    const double to_edge =
        std::min({std::abs(end[0] - box.delta_lo), std::abs(end[0] - box.delta_hi),
                  std::abs(end[1] - box.omega_lo), std::abs(end[1] - box.omega_hi)});
    EXPECT_LT(to_edge, 1e-9);
    for (const Vec2& p : b.points) ASSERT_TRUE(box.contains(p));
  }
}

TEST_P(TrmGridStrength, MembershipAgreesWithSimulationAwayFromTheBoundary) {
  const GflModel model = model_with_xc(GetParam());
  const StabilityDomain domain = trm(gfl_scenario(model));
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> delta(model.sep_delta() - 2 * kPi,
                                               model.sep_delta() + 2 * kPi);
  std::uniform_real_distribution<double> omega(-30.0, 30.0);
  constexpr double kMargin = 0.05;  // rad (ω scaled by 1/10): well above the tracing error
  int checked = 0, inside = 0;
  while (checked < 300) {
    const Vec2 x(delta(rng), omega(rng));
    if (distance_to_boundary(domain, x) < kMargin) continue;
    ++checked;
    const bool in = domain.contains(x);
    inside += in;
    EXPECT_EQ(in, settles_on_original_sep(model, x)) << "state (" << x[0] << ", " << x[1] << ")";
  }
  EXPECT_GT(inside, 20);  // the sample really probes both sides
  EXPECT_LT(inside, 280);
}

INSTANTIATE_TEST_SUITE_P(PaperGrids, TrmGridStrength, ::testing::Values(0.24, 0.36, 0.6));

TEST(Trm, AreaAgreesWithMonteCarloSimulation) {
  // Independent estimate: fraction of uniform random box states that settle on the SEP.
  const GflModel model = model_with_xc(0.36);
  TrmOptions options;  // a box whose edges cut through the domain's wraps and dips
  options.delta_left = options.delta_right = 2 * kPi;
  options.omega_lo = -20;
  options.omega_hi = 20;
  const StabilityDomain domain = trm(gfl_scenario(model), options);
  const Box& box = domain.box();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> delta(box.delta_lo, box.delta_hi),
      omega(box.omega_lo, box.omega_hi);
  constexpr int kSamples = 3000;
  int hits = 0;
  for (int k = 0; k < kSamples; ++k)
    hits += settles_on_original_sep(model, {delta(rng), omega(rng)});
  const double box_area = (box.delta_hi - box.delta_lo) * (box.omega_hi - box.omega_lo);
  const double p = static_cast<double>(hits) / kSamples;
  const double sigma = std::sqrt(p * (1 - p) / kSamples) * box_area;
  EXPECT_NEAR(domain.area(), p * box_area, 4 * sigma);  // 4 standard errors
}

TEST(Trm, MembershipOfTheSepAndOfFarStates) {
  const GflModel model = model_with_xc(0.36);
  const StabilityDomain domain = trm(gfl_scenario(model));
  EXPECT_TRUE(domain.contains({model.sep_delta(), 0.0}));
  EXPECT_FALSE(domain.contains({model.sep_delta() + 2 * kPi, 0.0}));  // the next SEP's basin
  EXPECT_FALSE(domain.contains({model.sep_delta(), 39.0}));           // runaway
}

}  // namespace
}  // namespace lyapkit
