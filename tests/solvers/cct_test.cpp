// Real CCT by simulation against the paper's Table II (SPEC §3).
#include "solvers/cct.h"

#include <gtest/gtest.h>

#include "lib/paper_reference.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

// The acceptance bound; SPEC says the model reproduces Table II to about 0.3%.
constexpr double kTableTolerance = 0.005;

using test::model_with_rf;

TEST(RealCct, MatchesTableTwoForAllFaultResistances) {
  for (size_t k = 0; k < paper::kFaultResistancesOhm.size(); ++k) {
    const CctResult r = real_cct(model_with_rf(paper::kFaultResistancesOhm[k]));
    ASSERT_TRUE(r.cct.has_value());
    EXPECT_NEAR(*r.cct, paper::kRealCct[k], kTableTolerance * paper::kRealCct[k])
        << "R_f = " << paper::kFaultResistancesOhm[k] << " ohm";
    EXPECT_LE(r.unstable_tc - r.stable_tc, 1e-5);  // bisection to 1e-5 s (SPEC §3)
  }
}

TEST(RealCct, BracketEndsAreStableAndUnstable) {
  const GflModel model = model_with_rf(1.0);
  const CctResult r = real_cct(model);
  EXPECT_TRUE(stable_after_clearing(model, r.stable_tc));
  EXPECT_FALSE(stable_after_clearing(model, r.unstable_tc));
}

TEST(RealCct, OmittingTheSwitchingJumpLengthensItClearly) {
  // SPEC §1: without the jump the CCT is about 7% too long.
  const GflModel model = model_with_rf(1.0);
  CctOptions no_jump;
  no_jump.switching_jumps = false;
  const double with = *real_cct(model).cct;
  const double without = *real_cct(model, no_jump).cct;
  EXPECT_GT(without, 1.04 * with);
  EXPECT_LT(without, 1.10 * with);
}

TEST(RealCct, ClearingJumpRestoresPostFaultUcq) {
  // Across clearing, ω changes by K_p ΔU_cq so that x_I = ω − K_p U_cq is continuous.
  const GflModel model = model_with_rf(1.0);
  const double t = 0.1;
  const Vec2 before = fault_on_state(model, t);
  const Vec2 after = clearing_state(model, t);
  const double kp = model.params().Kp;
  EXPECT_DOUBLE_EQ(before[0], after[0]);
  EXPECT_NEAR(before[1] - kp * model.stage(Stage::kFault).ucq(before[0]),
              after[1] - kp * model.stage(Stage::kPostFault).ucq(after[0]), 1e-12);
}

}  // namespace
}  // namespace lyapkit
