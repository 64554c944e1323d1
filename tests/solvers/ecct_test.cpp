// Estimated CCT (SPEC §4) against the real CCT: Table III for Zubov M = 16, φ = (1, 0, 0.05),
// conservative and within 1%; the ABLM approximations radical by about 5% and 65% (Table II).
#include "solvers/flow/ecct.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/gfl/paper_reference.h"
#include "lib/poly/polynomial2_internal.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/certify/certify.h"
#include "solvers/gfl/ablm.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "symbolic/dynamics.h"
#include "symbolic/model/model_file.h"
#include "symbolic/zubov.h"
#include "tests/expect_error.h"
#include "tests/flow_fixtures.h"
#include "tests/kick_model.h"
#include "tests/table_vi.h"
#include "tests/temp_model.h"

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
    const Polynomial2 V = dense2(
        zubov(taylor_gfl(model.stage(Stage::kPostFault), model.sep_delta(), {15}), zo).V, "test");
    const CriticalLevelResult r = critical_level(graded(V), post_fault_field(gfl_scenario(model)));
    EXPECT_TRUE(r.verified) << r.message;
    return ZubovLevel{V, r.c.value_or(0.0)};
  }();
  return level;
}

TEST(Ecct, ZubovTableThreeIsConservativeAndWithinOnePercent) {
  const ZubovLevel& z = zubov16();
  ASSERT_GT(z.c, 0.0);
  for (size_t k = 0; k < paper::kFaultResistancesOhm.size(); ++k) {
    const double rf = paper::kFaultResistancesOhm[k];
    const EcctResult e = ecct(gfl_scenario(model_with_rf(rf)), test::level_region(z.V, z.c));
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
  const std::optional<double> t = estimated_cct(gfl_scenario(model), test::level_region(z.V, z.c));
  ASSERT_TRUE(t.has_value());
  auto level_at = [&](double tc) {
    const Vec2 x = clearing_state(gfl_scenario(model), tc);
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
  const ScalarField norm = [](const StateRef& x) { return x.squaredNorm(); };
  EXPECT_FALSE(
      estimated_cct(gfl_scenario(model), EcctRegion::level_crossing(norm, 1e9), o).has_value());
  EXPECT_THROW(estimated_cct(gfl_scenario(model), EcctRegion::level_crossing(norm, INFINITY)),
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
        gfl_scenario(model),
        EcctRegion::level_crossing([&V](const Vec2& x) { return V.value(x); }, V.critical_level()));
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

// V = a x1² + b x1 x2 + d x2².
Polynomial quadratic_n(double a, double b, double d) {
  Polynomial v(2, 2);
  v.at({2, 0}) = a;
  v.at({1, 1}) = b;
  v.at({0, 2}) = d;
  return v;
}

TEST(Ecct, LevelAtTheCrossingIsC) {
  // The state after clearing at eCCT lies on V = c (the definition of the estimate).
  const ModelFile file = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  const Polynomial v = quadratic_n(1.0, 0.0, 0.01);
  const double c = 0.3;
  const auto t = estimated_cct(file.scenario(), sampled_ecct_region(file.scenario(), v, c));
  ASSERT_TRUE(t);
  EXPECT_GT(*t, 0.0);
  const Eigen::VectorXd cleared = clearing_state(file.scenario(), *t);
  EXPECT_NEAR(v.value(cleared - file.scenario().post_fault_equilibrium()), c, 1e-6);
}

TEST(Ecct, RejectsBadInput) {
  const ModelFile file = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  const FaultScenario& s = file.scenario();
  const Polynomial v = quadratic_n(1.0, 0.0, 0.01);
  const EcctRegion region = sampled_ecct_region(s, v, 0.3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test::expect_error([&] { sampled_ecct_region(s, Polynomial(3, 2), 0.3); }, "variables");
  test::expect_error([&] { sampled_ecct_region(s, v, nan); }, "critical level");
  test::expect_error([&] { ecct(s, EcctRegion{}); }, "no region");
  test::expect_error([&] { certified_ecct_region(s, v, CertifyResult{}); }, "no certified level");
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
  EvaluatorSpec spec;
  CertifyResult certificate;
};
CertifiedHeader certified_header(const ModelFile& model) {
  ZubovLyapunovOptions o;
  o.degree = default_certify_degree(model.dimension());
  CertifiedHeader h{
      zubov_evaluator_spec(model, build_zubov_lyapunov(model.scenario(), o, "test"), o), {}};
  h.certificate = certify_evaluator(model, h.spec);
  return h;
}

// The eCCT of the certified region is where the post-clearing state leaves what the header
// accepts: just before it the state is accepted and settles on the SEP (simulated), just after
// it the header rejects it; along the fault the region decides as the header does.
TEST(Ecct, CertifiedEstimateIsWhereTheHeaderStopsAcceptingTheClearingState) {
  const test::TempModel file(test::kKickModel);
  const ModelFile model = ModelFile::load(file.path());
  const FaultScenario& s = model.scenario();
  const CertifiedHeader h = certified_header(model);
  const EcctRegion region = certified_ecct_region(s, h.spec.V, h.certificate);
  const EcctResult e = ecct(s, region);
  ASSERT_TRUE(e.ecct && e.cct) << e.message;
  ASSERT_GT(*e.ecct, 0.0);
  EXPECT_LE(*e.ecct, *e.cct);
  EXPECT_TRUE(e.conservative);
  constexpr double kEps = 1e-6;  // s, well above event_tol
  const Eigen::VectorXd before = clearing_state(s, *e.ecct - kEps);
  const Eigen::VectorXd after = clearing_state(s, *e.ecct + kEps);
  EXPECT_TRUE(evaluator_is_inside(h.spec, CodegenPrecision::kDouble, before));
  EXPECT_FALSE(evaluator_is_inside(h.spec, CodegenPrecision::kDouble, after));
  EXPECT_TRUE(stable_after_clearing(s, *e.ecct - kEps));
  for (int k = 0; k <= 200; ++k) {
    const Eigen::VectorXd x = clearing_state(s, 0.01 * k);
    EXPECT_EQ(region.contains(x), evaluator_is_inside(h.spec, CodegenPrecision::kDouble, x)) << k;
  }
}

// W = 20: the clearing jump lands the state in a far valley of V below c. A V = c crossing is
// never seen there (no eCCT up to 2 s, what zubov --model said), but the state is outside the
// region and does not settle on the SEP (simulated): the eCCT is 0, for both regions.
TEST(Ecct, AClearingJumpOutOfTheRegionGivesZero) {
  const test::TempModel file(test::kKickModel);
  const ModelFile model = ModelFile::load(file.path(), {"W=20"});
  const FaultScenario& s = model.scenario();
  const CertifiedHeader h = certified_header(model);
  const Eigen::VectorXd cleared = clearing_state(s, 0.0);
  ASSERT_LT(h.spec.V.value(cleared - s.post_fault_equilibrium()), *h.certificate.c_certified);
  EXPECT_FALSE(stable_after_clearing(s, 0.0));
  const EcctResult certified = ecct(s, certified_ecct_region(s, h.spec.V, h.certificate));
  ASSERT_TRUE(certified.ecct) << certified.message;
  EXPECT_EQ(*certified.ecct, 0.0);
  const EcctResult sampled = ecct(s, sampled_ecct_region(s, h.spec.V, h.spec.level));
  ASSERT_TRUE(sampled.ecct) << sampled.message;
  EXPECT_EQ(*sampled.ecct, 0.0);
}

// Without an eCCT the message names the region the state stays in, not a level crossing.
TEST(Ecct, NoEstimateSaysTheStateStaysInTheRegion) {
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
