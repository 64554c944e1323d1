// Real CCT by simulation against the paper's Table II (SPEC §3).
#include "solvers/flow/cct.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "lib/gfl/gfl_system.h"
#include "lib/gfl/paper_reference.h"
#include "symbolic/model/model_file.h"
#include "tests/expect_error.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

// The acceptance bound; SPEC says the model reproduces Table II to about 0.3%.
constexpr double kTableTolerance = 0.005;

using test::model_with_rf;

TEST(RealCct, MatchesTableTwoForAllFaultResistances) {
  for (size_t k = 0; k < paper::kFaultResistancesOhm.size(); ++k) {
    const CctResult r = real_cct(gfl_scenario(model_with_rf(paper::kFaultResistancesOhm[k])));
    ASSERT_TRUE(r.cct.has_value());
    EXPECT_NEAR(*r.cct, paper::kRealCct[k], kTableTolerance * paper::kRealCct[k])
        << "R_f = " << paper::kFaultResistancesOhm[k] << " ohm";
    EXPECT_LE(r.unstable_tc - r.stable_tc, 1e-5);  // bisection to 1e-5 s (SPEC §3)
  }
}

TEST(RealCct, BracketEndsAreStableAndUnstable) {
  const FaultScenario model = gfl_scenario(model_with_rf(1.0));
  const CctResult r = real_cct(model);
  EXPECT_TRUE(stable_after_clearing(model, r.stable_tc));
  EXPECT_FALSE(stable_after_clearing(model, r.unstable_tc));
}

TEST(RealCct, OmittingTheSwitchingJumpLengthensItClearly) {
  // SPEC §1: without the jump the CCT is about 7% too long.
  const FaultScenario model = gfl_scenario(model_with_rf(1.0));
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
  const Vec2 before = fault_on_state(gfl_scenario(model), t);
  const Vec2 after = clearing_state(gfl_scenario(model), t);
  const double kp = model.params().Kp;
  EXPECT_DOUBLE_EQ(before[0], after[0]);
  EXPECT_NEAR(before[1] - kp * model.stage(Stage::kFault).ucq(before[0]),
              after[1] - kp * model.stage(Stage::kPostFault).ucq(after[0]), 1e-12);
}

std::string model_path(const std::string& name) {
  return std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml";
}

// The bar: models/gfl.toml reproduces the built-in CCT. Both runs bisect the same
// brackets with the same integrator settings, so they differ only where a right-hand side
// rounding (1e-16) flips a classification next to the CCT itself.
constexpr double kSameCct = 1e-6;  // s

TEST(RealCct, GflFileGivesTheBuiltInCct) {
  for (double rf : {3.0, 1.0}) {
    const ModelFile file = ModelFile::load(model_path("gfl"), {"Rf_ohm=" + std::to_string(rf)});
    const CctResult want = real_cct(gfl_scenario(test::model_with_rf(rf)));
    const CctResult got = real_cct(file.scenario());
    ASSERT_TRUE(want.cct && got.cct);
    EXPECT_NEAR(*got.cct, *want.cct, kSameCct) << "R_f = " << rf;
  }
}

TEST(RealCct, ClearingStateAppliesBothJumps) {
  // At t_c = 0 the state is the pre-fault SEP jumped into the fault and back: δ unchanged,
  // ω back to 0 (the two jumps cancel).
  const GflModel model = test::model_with_rf(1.0);
  const Eigen::VectorXd x = clearing_state(gfl_scenario(model), 0.0);
  EXPECT_DOUBLE_EQ(x[0], model.sep_delta());
  EXPECT_NEAR(x[1], 0.0, 1e-12);
  const Eigen::VectorXd fault_on = gfl_scenario(model).fault_start();
  EXPECT_NEAR(fault_on[1], model.fault_start()[1], 1e-12);
}

TEST(FirstInstability, FindsAKnownThresholdAndSkipsNoLaterWindow) {
  const double threshold = 0.1234567;  // s: stable below it
  const CctResult r = first_instability([&](double t) { return t < threshold; }, CctOptions{});
  ASSERT_TRUE(r.cct);
  EXPECT_LE(*r.cct, threshold);
  EXPECT_GT(r.unstable_tc, threshold - 1e-12);
  EXPECT_LE(r.unstable_tc - r.stable_tc, CctOptions{}.tolerance);
  // Stable again from 0.5 s on: the scan stops at the first instability.
  const CctResult w =
      first_instability([&](double t) { return t < threshold || t > 0.5; }, CctOptions{});
  EXPECT_LE(*w.cct, threshold);
  const CctResult none = first_instability([](double) { return true; }, CctOptions{});
  EXPECT_FALSE(none.cct);
  EXPECT_EQ(none.stable_tc, CctOptions{}.t_max);
  CctOptions bad;
  bad.tolerance = 0;
  test::expect_error([&] { first_instability([](double) { return true; }, bad); }, "tolerance");
}

TEST(RealCct, ModelWithoutFaultStageHasNoCct) {
  const ModelFile file = ModelFile::load(model_path("vanderpol"));
  test::expect_error([&] { real_cct(file.scenario()); }, "vanderpol");
  test::expect_error([&] { real_cct(file.scenario()); }, "no fault stage");
  test::expect_error([&] { clearing_state(file.scenario(), 0.1); }, "no fault stage");
  test::expect_error([&] { stable_after_clearing(file.scenario(), 0.1); }, "no fault stage");
}

TEST(RealCct, RejectsZeroNegativeAndNanOptions) {
  const ModelFile file = ModelFile::load(model_path("smib"));
  const FaultScenario& s = file.scenario();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double CctOptions::*field;
    const char* name;
  };
  for (const Case& c :
       {Case{&CctOptions::t_max, "t_max"}, Case{&CctOptions::scan_step, "scan_step"},
        Case{&CctOptions::tolerance, "tolerance"}})
    for (double bad : {0.0, -1.0, nan}) {
      CctOptions o;
      o.*(c.field) = bad;
      test::expect_error([&] { real_cct(s, o); }, c.name);
      test::expect_error([&] { clearing_state(s, 0.1, o); }, c.name);
      test::expect_error([&] { stable_after_clearing(s, 0.1, o); }, c.name);
    }
  for (double bad : {0.0, -1.0, nan}) {
    CctOptions o;
    o.classify.t_max = bad;
    test::expect_error([&] { real_cct(s, o); }, "classify.t_max");
    o = {};
    o.classify.capture_radius = bad;
    test::expect_error([&] { real_cct(s, o); }, "classify.capture_radius");
    o = {};
    o.classify.ode.rtol = bad;
    test::expect_error([&] { real_cct(s, o); }, "ode.rtol");
    o = {};
    o.classify.ode.max_step = bad;
    test::expect_error([&] { real_cct(s, o); }, "ode.max_step");
    o = {};
    o.classify.ode.atol = bad;
    test::expect_error([&] { stable_after_clearing(s, 0.1, o); }, "ode.atol");
    o = {};
    o.classify.ode.first_step = bad;
    test::expect_error([&] { clearing_state(s, 0.1, o); }, "ode.first_step");
    o = {};
    o.classify.ode.event_tol = bad;
    test::expect_error([&] { real_cct(s, o); }, "ode.event_tol");
    test::expect_error([&] { clearing_state(s, bad == 0.0 ? -1.0 : bad); }, "clearing time");
  }
  for (int bad : {0, -1}) {
    CctOptions o;
    o.classify.max_revolutions = bad;
    test::expect_error([&] { real_cct(s, o); }, "classify.max_revolutions");
  }
}

}  // namespace
}  // namespace lyapkit
