#include "solvers/scenario_cct.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "lib/gfl_system.h"
#include "solvers/cct.h"
#include "symbolic/model_file.h"
#include "tests/expect_error.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

std::string model_path(const std::string& name) {
  return std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml";
}

// The bar: models/gfl.toml reproduces the built-in CCT. Both runs bisect the same
// brackets with the same integrator settings, so they differ only where a right-hand side
// rounding (1e-16) flips a classification next to the CCT itself.
constexpr double kSameCct = 1e-6;  // s

TEST(ScenarioCct, GflFileGivesTheBuiltInCct) {
  for (double rf : {3.0, 1.0}) {
    const ModelFile file = ModelFile::load(model_path("gfl"), {"Rf_ohm=" + std::to_string(rf)});
    const CctResult want = real_cct(test::model_with_rf(rf));
    const CctResult got = real_cct(file.scenario());
    ASSERT_TRUE(want.cct && got.cct);
    EXPECT_NEAR(*got.cct, *want.cct, kSameCct) << "R_f = " << rf;
  }
}

TEST(ScenarioCct, BuiltInScenarioGivesTheBuiltInCct) {
  const GflModel model = test::model_with_rf(1.0);
  const CctResult want = real_cct(model);
  const CctResult got = real_cct(gfl_scenario(model));
  ASSERT_TRUE(want.cct && got.cct);
  EXPECT_NEAR(*got.cct, *want.cct, kSameCct);
  EXPECT_TRUE(stable_after_clearing_n(gfl_scenario(model), got.stable_tc));
  EXPECT_FALSE(stable_after_clearing_n(gfl_scenario(model), got.unstable_tc));
}

TEST(ScenarioCct, ClearingStateAppliesBothJumps) {
  // At t_c = 0 the state is the pre-fault SEP jumped into the fault and back: δ unchanged,
  // ω back to 0 (the two jumps cancel).
  const GflModel model = test::model_with_rf(1.0);
  const Eigen::VectorXd x = clearing_state_n(gfl_scenario(model), 0.0);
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

TEST(ScenarioCct, ModelWithoutFaultStageHasNoCct) {
  const ModelFile file = ModelFile::load(model_path("vanderpol"));
  test::expect_error([&] { real_cct(file.scenario()); }, "vanderpol");
  test::expect_error([&] { real_cct(file.scenario()); }, "no fault stage");
  test::expect_error([&] { clearing_state_n(file.scenario(), 0.1); }, "no fault stage");
  test::expect_error([&] { stable_after_clearing_n(file.scenario(), 0.1); }, "no fault stage");
}

TEST(ScenarioCct, RejectsZeroNegativeAndNanOptions) {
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
      test::expect_error([&] { clearing_state_n(s, 0.1, o); }, c.name);
      test::expect_error([&] { stable_after_clearing_n(s, 0.1, o); }, c.name);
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
    test::expect_error([&] { stable_after_clearing_n(s, 0.1, o); }, "ode.atol");
    o = {};
    o.classify.ode.first_step = bad;
    test::expect_error([&] { clearing_state_n(s, 0.1, o); }, "ode.first_step");
    o = {};
    o.classify.ode.event_tol = bad;
    test::expect_error([&] { real_cct(s, o); }, "ode.event_tol");
    test::expect_error([&] { clearing_state_n(s, bad == 0.0 ? -1.0 : bad); }, "clearing time");
  }
  for (int bad : {0, -1}) {
    CctOptions o;
    o.classify.max_revolutions = bad;
    test::expect_error([&] { real_cct(s, o); }, "classify.max_revolutions");
  }
}

}  // namespace
}  // namespace lyapkit
