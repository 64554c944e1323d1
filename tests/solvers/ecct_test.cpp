// Estimated CCT (SPEC §4) against the real CCT: Table III for Zubov M = 16, φ = (1, 0, 0.05),
// conservative and within 1%; the ABLM approximations radical by about 5% and 65% (Table II).
#include "solvers/ecct.h"

#include <gtest/gtest.h>

#include "lib/error.h"
#include "lib/paper_reference.h"
#include "solvers/critical_level.h"
#include "symbolic/ablm.h"
#include "symbolic/dynamics.h"
#include "symbolic/zubov.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

// SPEC §4: with q = (1, 0, 0.05) at M = 16 estimates within 1% of the real CCT are reachable.
constexpr double kZubovErrorBound = 0.01;
// Table III quotes four digits and our real CCT differs from Table II by up to ~0.3%.
constexpr double kPaperTableTolerance = 0.005;

using test::model_with_rf;

// The post-fault system does not depend on R_f: one V and c serve every fault.
struct ZubovLevel {
  Polynomial2 V;
  double c = 0;
};
const ZubovLevel& zubov16() {
  static const ZubovLevel level = [] {
    const GflModel model{Params{}};
    ZubovOptions zo;
    zo.degree = 16;
    zo.q = {1.0, 0.0, 0.05};
    const ZubovResult zu =
        zubov(taylor_gfl(model.stage(Stage::kPostFault), model.sep_delta(), {15}), zo);
    const CriticalLevelResult r = critical_level(zu.V, post_fault_field(model));
    EXPECT_TRUE(r.verified) << r.message;
    return ZubovLevel{zu.V, r.c.value_or(0.0)};
  }();
  return level;
}

TEST(Ecct, ZubovTableThreeIsConservativeAndWithinOnePercent) {
  const ZubovLevel& z = zubov16();
  ASSERT_GT(z.c, 0.0);
  for (size_t k = 0; k < paper::kFaultResistancesOhm.size(); ++k) {
    const double rf = paper::kFaultResistancesOhm[k];
    const EcctResult e = ecct(model_with_rf(rf), z.V, z.c);
    ASSERT_TRUE(e.ecct && e.cct && e.error) << "R_f = " << rf << ": " << e.message;
    EXPECT_TRUE(e.conservative) << "R_f = " << rf << ": " << e.message;
    EXPECT_LE(*e.ecct, *e.cct);
    EXPECT_GE(*e.error, 0.0);
    EXPECT_LT(*e.error, kZubovErrorBound) << "R_f = " << rf << ": " << e.message;
    EXPECT_NEAR(*e.ecct, paper::kZubovCct[k], kPaperTableTolerance * paper::kZubovCct[k])
        << "R_f = " << rf;
  }
}

TEST(Ecct, EstimateIsTheFirstCrossingOfTheLevel) {
  const ZubovLevel& z = zubov16();
  const GflModel model = model_with_rf(1.0);
  const std::optional<double> t = estimated_cct(
      model, [&z](const Vec2& x) { return z.V.value(x[0], x[1]); }, z.c);
  ASSERT_TRUE(t.has_value());
  auto level_at = [&](double tc) {
    const Vec2 x = clearing_state(model, tc);
    return z.V.value(x[0] - model.sep_delta(), x[1]) - z.c;
  };
  EXPECT_NEAR(level_at(*t), 0.0, 1e-5);
  EXPECT_LT(level_at(*t - 1e-6), 0.0);  // located to 1e-6 s
  EXPECT_GT(level_at(*t + 1e-6), 0.0);
  for (double s = 0.01; s < *t - 1e-3; s += 0.01) EXPECT_LT(level_at(s), 0.0) << "t = " << s;
}

TEST(Ecct, LevelNeverReachedGivesNoEstimate) {
  const GflModel model = model_with_rf(1.0);
  EcctOptions o;
  o.t_max = 0.05;
  EXPECT_FALSE(estimated_cct(
                   model, [](const Vec2& x) { return x.squaredNorm(); }, 1e9, o)
                   .has_value());
  EXPECT_THROW(estimated_cct(
                   model, [](const Vec2& x) { return x.squaredNorm(); }, INFINITY),
               Error);
}

// SPEC §4: read as there, the model reproduces Table II's ray and trapezoid rows to within
// about 0.5%; 0.75% leaves room for the paper's 4-digit rounding.
constexpr double kAblmPaperTolerance = 0.0075;

void expect_ablm_radical(AblmApproximation approximation, double lo, double hi) {
  const auto& paper_ecct =
      approximation == AblmApproximation::kRay ? paper::kRayCct : paper::kTrapezoidCct;
  for (size_t k = 0; k < paper::kFaultResistancesOhm.size(); ++k) {
    const double rf = paper::kFaultResistancesOhm[k];
    const GflModel model = model_with_rf(rf);
    const AblmFunction V(model.stage(Stage::kPostFault), model.sep_delta(), approximation);
    const EcctResult e = ecct(
        model, [&V](const Vec2& x) { return V.value(x); }, V.critical_level());
    ASSERT_TRUE(e.error.has_value()) << "R_f = " << rf << ": " << e.message;
    EXPECT_FALSE(e.conservative) << "R_f = " << rf;
    EXPECT_GT(*e.error, lo) << "R_f = " << rf;
    EXPECT_LT(*e.error, hi) << "R_f = " << rf;
    ASSERT_TRUE(e.ecct.has_value());
    EXPECT_NEAR(*e.ecct, paper_ecct[k], kAblmPaperTolerance * paper_ecct[k]) << "R_f = " << rf;
  }
}

TEST(Ecct, AblmRayIsAboutFivePercentRadical) {
  expect_ablm_radical(AblmApproximation::kRay, -0.08, -0.02);
}

TEST(Ecct, AblmTrapezoidIsAboutSixtyFivePercentRadical) {
  expect_ablm_radical(AblmApproximation::kTrapezoid, -0.75, -0.55);
}

}  // namespace
}  // namespace lyapkit
