#include "solvers/scenario_ecct.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lib/gfl_system.h"
#include "lib/polynomial.h"
#include "solvers/certified_evaluator.h"
#include "solvers/certify_n.h"
#include "solvers/ecct.h"
#include "solvers/scenario_cct.h"
#include "solvers/zubov_lyapunov_n.h"
#include "symbolic/model_file.h"
#include "tests/expect_error.h"
#include "tests/kick_model.h"
#include "tests/table_vi.h"
#include "tests/temp_model.h"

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
    const EcctResult got =
        ecct(scenario, sampled_ecct_region(scenario, quadratic_n(1.0, 0.0, 0.01), c));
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
  const auto t = estimated_cct(file.scenario(), sampled_ecct_region(file.scenario(), v, c));
  ASSERT_TRUE(t);
  EXPECT_GT(*t, 0.0);
  const Eigen::VectorXd cleared = clearing_state_n(file.scenario(), *t);
  EXPECT_NEAR(v.value(cleared - file.scenario().post_fault_equilibrium()), c, 1e-6);
}

TEST(ScenarioEcct, RejectsBadInput) {
  const ModelFile file = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  const FaultScenario& s = file.scenario();
  const PolynomialN v = quadratic_n(1.0, 0.0, 0.01);
  const EcctRegionN region = sampled_ecct_region(s, v, 0.3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test::expect_error([&] { sampled_ecct_region(s, PolynomialN(3, 2), 0.3); }, "variables");
  test::expect_error([&] { sampled_ecct_region(s, v, nan); }, "critical level");
  test::expect_error([&] { ecct(s, EcctRegionN{}); }, "no region");
  test::expect_error([&] { certified_ecct_region(s, v, CertifyResultN{}); }, "no certified level");
  for (double bad : {0.0, -1.0, nan}) {
    EcctOptions o;
    o.t_max = bad;
    test::expect_error([&] { ecct(s, region, o); }, "t_max");
    o = {};
    o.ode.max_step = bad;
    test::expect_error([&] { ecct(s, region, o); }, "ode.max_step");
    o = {};
    o.ode.rtol = bad;
    test::expect_error([&] { estimated_cct(s, region, o); }, "ode.rtol");
    o = {};
    o.cct.tolerance = bad;
    test::expect_error([&] { ecct(s, region, o); }, "tolerance");
    o = {};
    o.cct.classify.t_max = bad;
    test::expect_error([&] { ecct(s, region, o); }, "classify.t_max");
  }
  const ModelFile vdp = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/vanderpol.toml");
  test::expect_error([&] { ecct(vdp.scenario(), sampled_ecct_region(vdp.scenario(), v, 0.3)); },
                     "no fault stage");
}

// The header `codegen --model` writes for a model file (certified region) and its certificate.
struct CertifiedHeader {
  EvaluatorSpecN spec;
  CertifyResultN certificate;
};
CertifiedHeader certified_header(const ModelFile& model) {
  ZubovLyapunovNOptions o;
  o.degree = default_certify_degree(model);
  CertifiedHeader h{zubov_evaluator_spec(model, build_zubov_lyapunov(model, o, "test"), o), {}};
  h.certificate = certify_evaluator(model, h.spec);
  return h;
}

// The eCCT of the certified region is where the post-clearing state leaves what the header
// accepts: just before it the state is accepted and settles on the SEP (simulated), just after
// it the header rejects it; along the fault the region decides as the header does.
TEST(ScenarioEcct, CertifiedEstimateIsWhereTheHeaderStopsAcceptingTheClearingState) {
  const test::TempModel file(test::kKickModel);
  const ModelFile model = ModelFile::load(file.path());
  const FaultScenario& s = model.scenario();
  const CertifiedHeader h = certified_header(model);
  const EcctRegionN region = certified_ecct_region(s, h.spec.V, h.certificate);
  const EcctResult e = ecct(s, region);
  ASSERT_TRUE(e.ecct && e.cct) << e.message;
  ASSERT_GT(*e.ecct, 0.0);
  EXPECT_LE(*e.ecct, *e.cct);
  EXPECT_TRUE(e.conservative);
  constexpr double kEps = 1e-6;  // s, well above event_tol
  const Eigen::VectorXd before = clearing_state_n(s, *e.ecct - kEps);
  const Eigen::VectorXd after = clearing_state_n(s, *e.ecct + kEps);
  EXPECT_TRUE(evaluator_is_inside(h.spec, CodegenPrecision::kDouble, before));
  EXPECT_FALSE(evaluator_is_inside(h.spec, CodegenPrecision::kDouble, after));
  EXPECT_TRUE(stable_after_clearing_n(s, *e.ecct - kEps));
  for (int k = 0; k <= 200; ++k) {
    const Eigen::VectorXd x = clearing_state_n(s, 0.01 * k);
    EXPECT_EQ(region.contains(x), evaluator_is_inside(h.spec, CodegenPrecision::kDouble, x)) << k;
  }
}

// W = 20: the clearing jump lands the state in a far valley of V below c. A V = c crossing is
// never seen there (no eCCT up to 2 s, what zubov --model said), but the state is outside the
// region and does not settle on the SEP (simulated): the eCCT is 0, for both regions.
TEST(ScenarioEcct, AClearingJumpOutOfTheRegionGivesZero) {
  const test::TempModel file(test::kKickModel);
  const ModelFile model = ModelFile::load(file.path(), {"W=20"});
  const FaultScenario& s = model.scenario();
  const CertifiedHeader h = certified_header(model);
  const Eigen::VectorXd cleared = clearing_state_n(s, 0.0);
  ASSERT_LT(h.spec.V.value(cleared - s.post_fault_equilibrium()), *h.certificate.c_certified);
  EXPECT_FALSE(stable_after_clearing_n(s, 0.0));
  const EcctResult certified = ecct(s, certified_ecct_region(s, h.spec.V, h.certificate));
  ASSERT_TRUE(certified.ecct) << certified.message;
  EXPECT_EQ(*certified.ecct, 0.0);
  const EcctResult sampled = ecct(s, sampled_ecct_region(s, h.spec.V, h.spec.level));
  ASSERT_TRUE(sampled.ecct) << sampled.message;
  EXPECT_EQ(*sampled.ecct, 0.0);
}

// Without an eCCT the message names the region the state stays in, not a level crossing.
TEST(ScenarioEcct, NoEstimateSaysTheStateStaysInTheRegion) {
  const ModelFile file = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  EcctOptions o;
  o.t_max = 0.05;  // s, far below the eCCT of {V <= 0.3}
  const EcctResult e = ecct(
      file.scenario(), sampled_ecct_region(file.scenario(), quadratic_n(1.0, 0.0, 0.01), 0.3), o);
  EXPECT_FALSE(e.ecct);
  EXPECT_FALSE(e.conservative);
  EXPECT_NE(e.message.find("the post-clearing state stays in the sampled region {V <= 0.3}"),
            std::string::npos)
      << e.message;
  EXPECT_NE(e.message.find("t_max = 0.05 s"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace lyapkit
