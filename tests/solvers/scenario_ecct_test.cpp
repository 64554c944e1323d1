#include "solvers/scenario_ecct.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lib/gfl_system.h"
#include "lib/polynomial.h"
#include "solvers/ecct.h"
#include "solvers/scenario_cct.h"
#include "symbolic/model_file.h"
#include "tests/expect_error.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

// V = a x1² + b x1 x2 + d x2², as the 2-state and the n-state polynomial.
Polynomial2 quadratic2(double a, double b, double d) {
  Polynomial2 v(2);
  v.at(2, 0) = a;
  v.at(1, 1) = b;
  v.at(0, 2) = d;
  return v;
}
PolynomialN quadratic_n(double a, double b, double d) {
  PolynomialN v(2, 2);
  v.at({2, 0}) = a;
  v.at({1, 1}) = b;
  v.at({0, 2}) = d;
  return v;
}

// Both locate the same level crossing on the same dopri5 trajectory to event_tol = 1e-9 s;
// the n-state right-hand side (GflSystem) is the 2-state one, so they agree to that.
constexpr double kSameCrossing = 1e-8;  // s

TEST(ScenarioEcct, BuiltInScenarioMatchesTheTwoStateEstimate) {
  const GflModel model = test::model_with_rf(1.0);
  const FaultScenario scenario = gfl_scenario(model);
  for (double c : {0.2, 0.5, 1.0}) {
    const EcctResult want = ecct(model, quadratic2(1.0, 0.0, 0.01), c);
    const EcctResult got = ecct(scenario, quadratic_n(1.0, 0.0, 0.01), c);
    ASSERT_TRUE(want.ecct && got.ecct) << c;
    EXPECT_NEAR(*got.ecct, *want.ecct, kSameCrossing) << c;
    ASSERT_TRUE(want.cct && got.cct);
    EXPECT_NEAR(*got.cct, *want.cct, 1e-6);
    EXPECT_EQ(got.conservative, *got.ecct <= *got.cct);
    EXPECT_NEAR(*got.error, (*got.cct - *got.ecct) / *got.cct, 1e-15);
  }
}

TEST(ScenarioEcct, LevelAtTheCrossingIsC) {
  // The state after clearing at eCCT lies on V = c (the definition of the estimate).
  const ModelFile file = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  const PolynomialN v = quadratic_n(1.0, 0.0, 0.01);
  const double c = 0.3;
  const auto t = estimated_cct(file.scenario(), v, c);
  ASSERT_TRUE(t);
  EXPECT_GT(*t, 0.0);
  const Eigen::VectorXd cleared = clearing_state_n(file.scenario(), *t);
  EXPECT_NEAR(v.value(cleared - file.scenario().post_fault_equilibrium()), c, 1e-6);
}

TEST(ScenarioEcct, RejectsBadInput) {
  const ModelFile file = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  const FaultScenario& s = file.scenario();
  const PolynomialN v = quadratic_n(1.0, 0.0, 0.01);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test::expect_error([&] { ecct(s, PolynomialN(3, 2), 0.3); }, "variables");
  test::expect_error([&] { ecct(s, v, nan); }, "critical level");
  for (double bad : {0.0, -1.0, nan}) {
    EcctOptions o;
    o.t_max = bad;
    test::expect_error([&] { ecct(s, v, 0.3, o); }, "t_max");
    o = {};
    o.ode.max_step = bad;
    test::expect_error([&] { ecct(s, v, 0.3, o); }, "ode.max_step");
    o = {};
    o.ode.rtol = bad;
    test::expect_error([&] { estimated_cct(s, v, 0.3, o); }, "ode.rtol");
    o = {};
    o.cct.tolerance = bad;
    test::expect_error([&] { ecct(s, v, 0.3, o); }, "tolerance");
    o = {};
    o.cct.classify.t_max = bad;
    test::expect_error([&] { ecct(s, v, 0.3, o); }, "classify.t_max");
  }
  const ModelFile vdp = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/vanderpol.toml");
  test::expect_error([&] { ecct(vdp.scenario(), v, 0.3); }, "no fault stage");
}

}  // namespace
}  // namespace lyapkit
