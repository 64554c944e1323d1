#include "solvers/methods/atrm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "lib/error.h"
#include "lib/gfl/model.h"
#include "lib/poly/two_variable.h"
#include "solvers/certify/certify.h"
#include "solvers/flow/cct.h"
#include "solvers/level/critical_level.h"
#include "tests/flow_fixtures.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

using test::model_with_rf;
using test::table_vi_with;

// The paper's unsound one-expansion ATRM is 8–9 % low (Table IV); the sound default must beat
// it while certified (proved by the interval prover, not only sampled).
constexpr double kPaperAtrmError = 0.08;

TEST(Atrm, SoundDefaultIsCertifiedAndConservativeForEveryFaultResistance) {
  for (double rf : {3.0, 1.0, 0.5, 0.1}) {
    const GflModel model = model_with_rf(rf);
    const AtrmResult r = atrm(model);
    const double cct = *real_cct(gfl_scenario(model)).cct;  // independent of atrm's own CCT
    ASSERT_TRUE(r.sound_start);
    ASSERT_TRUE(r.sampled) << "R_f " << rf;
    ASSERT_TRUE(r.certificate);
    EXPECT_EQ(r.certificate->level, r.k0);  // the region {V ≤ k0} itself is proved
    ASSERT_TRUE(r.certified) << "R_f " << rf << ": " << r.certificate->proof.message;
    const AtrmExpansion& last = r.expansions.back();
    ASSERT_TRUE(last.ecct);
    EXPECT_TRUE(last.check.verified);
    EXPECT_GE(*last.check.c, r.k0);
    EXPECT_LE(*last.ecct, cct) << "R_f " << rf;
    EXPECT_TRUE(r.conservative);
    EXPECT_LT((cct - *last.ecct) / cct, kPaperAtrmError) << "R_f " << rf;
  }
}

TEST(Atrm, EveryExpansionIsConservativeAndNoWorseThanTheOneBefore) {
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.degrees = {4, 8, 12};
  o.certify = false;  // the expansions' sampled checks are the subject
  const AtrmResult r = atrm(model, o);
  const double cct = *real_cct(gfl_scenario(model)).cct;
  ASSERT_EQ(r.expansions.size(), 3u);
  EXPECT_FALSE(r.certificate);
  EXPECT_FALSE(r.certified);
  EXPECT_FALSE(r.conservative);  // not without the proof
  double previous = 0;
  for (const auto& x : r.expansions) {
    EXPECT_TRUE(x.sampled) << "N " << x.degree;
    ASSERT_TRUE(x.ecct);
    EXPECT_LE(*x.ecct, cct) << "N " << x.degree;
    EXPECT_FALSE(x.fell_back) << "N " << x.degree;  // the growth is real, not the guard's
    EXPECT_GE(*x.ecct, previous) << "N " << x.degree;
    EXPECT_GT(x.t_s, x.t_used);
    previous = *x.ecct;
  }
}

TEST(Atrm, TsIsWhereTheLevelCheckFirstFails) {
  // Just past t_s the critical level of V_t is below k0 (or unverified); at t_used it is not.
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.degrees = {6};
  o.certify = false;
  const AtrmResult r = atrm(model, o);
  const AtrmExpansion& x = r.expansions[0];
  ASSERT_TRUE(x.t_s_found);
  EXPECT_LE(x.t_s - x.t_used, o.t_tol);
  EXPECT_GT(x.t_s, 0.0);
  EXPECT_TRUE(x.sampled);
}

// The paper's start fails the sampled check, and the prover refutes its region: a point with
// V ≤ k0 and V̇ > 0, here checked with the model's double dynamics.
TEST(Atrm, PaperStartRunsButIsReportedUncertified) {
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.v0 = std::array<double, 3>{1.0, 0.0, 0.01};
  o.k0 = 0.8;
  o.degrees = {4, 8, 12};
  const AtrmResult r = atrm(model, o);
  EXPECT_FALSE(r.sound_start);
  EXPECT_FALSE(r.sampled);
  EXPECT_FALSE(r.certified);
  EXPECT_FALSE(r.conservative);
  for (const auto& x : r.expansions) EXPECT_FALSE(x.sampled);
  ASSERT_TRUE(r.certificate);
  EXPECT_EQ(r.certificate->decision, CertifyDecision::kRefuted) << r.certificate->proof.message;
  ASSERT_TRUE(r.certificate->counterexample);
  const std::vector<double>& p = r.certificate->counterexample->point;
  const Eigen::Vector2d x(p[0], p[1]);
  const Polynomial2& V = r.reported().V;
  EXPECT_LE(V.value(x[0], x[1]), r.k0);
  EXPECT_GT(V.gradient(x[0], x[1]).dot(post_fault_field(model)(x)), 0);
  EXPECT_GT(r.expansions[0].t_s, 0.0);
  EXPECT_NE(r.message.find("not a Lyapunov function"), std::string::npos);
}

// V̇0 of the paper's start (V0 = x1² + 0.01 x2², k0 = 0.8) on its ellipse, straight from eq. (3)
// with the post-fault coefficients: x = (√0.8 cos θ, √80 sin θ).
struct PaperEllipse {
  StageModel post;
  double sep;
  Eigen::Vector2d point(double theta) const {
    return {std::sqrt(0.8) * std::cos(theta), std::sqrt(80.0) * std::sin(theta)};
  }
  double vdot(double theta) const {
    const Eigen::Vector2d x = point(theta);
    const double a = x[0] + sep - post.theta1;
    const double omega_dot = post.Pm - post.Pe * std::sin(a) - post.D * std::cos(a) * x[1];
    return 2 * x[0] * x[1] + 0.02 * x[1] * omega_dot;
  }
};

TEST(Atrm, PaperStartHasIncreasingVdotOnTwoArcsOfItsEllipse) {
  const GflModel model = model_with_rf(1.0);
  const PaperEllipse ellipse{model.stage(Stage::kPostFault), model.sep_delta()};
  Polynomial2 V0(2);
  V0.at(2, 0) = 1.0;
  V0.at(0, 2) = 0.01;
  const auto arcs = positive_vdot_arcs(V0, 0.8, post_fault_field(model));
  // Independently: V̇0 > 0 on a fine θ grid; the arcs' ends must lie within one grid step
  // (|dx/dθ| ≤ √80 rad/s per rad) of the library's bisected ends.
  constexpr int kGrid = 200000;
  const double step = 2 * 3.14159265358979323846 / kGrid;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> scanned;  // (from, to)
  bool open = false;
  for (int k = 0; k < kGrid; ++k) {
    const double theta = step * k;
    if (ellipse.vdot(theta) > 0) {
      if (!open) scanned.push_back({ellipse.point(theta - step), ellipse.point(theta)});
      scanned.back().second = ellipse.point(theta);
      open = true;
    } else {
      open = false;
    }
  }
  const double kEndTolerance = 2 * std::sqrt(80.0) * step;  // two grid steps along the ellipse
  ASSERT_EQ(scanned.size(), 2u);
  ASSERT_EQ(arcs.size(), 2u);
  for (size_t a = 0; a < 2; ++a) {
    EXPECT_LT((arcs[a].begin - scanned[a].first).norm(), kEndTolerance) << "arc " << a;
    EXPECT_LT((arcs[a].end - scanned[a].second).norm(), kEndTolerance) << "arc " << a;
    EXPECT_GT(arcs[a].max_vdot, 0.0);
  }
  // What the README states: the main arc from (0.894, 0) to (0.73, 5.2), δ above the SEP and
  // ω > 0 (where clearing states leave); the second from (−0.894, 0.36) to (−0.894, 0).
  constexpr double kReadmeDigits = 0.01;  // the README quotes 2-3 digits
  EXPECT_NEAR(arcs[0].begin[0], 0.894, kReadmeDigits);
  EXPECT_NEAR(arcs[0].begin[1], 0.0, kReadmeDigits);
  EXPECT_NEAR(arcs[0].end[0], 0.73, kReadmeDigits);
  EXPECT_NEAR(arcs[0].end[1], 5.2, kReadmeDigits);
  EXPECT_NEAR(arcs[1].begin[0], -0.894, kReadmeDigits);
  EXPECT_NEAR(arcs[1].begin[1], 0.36, kReadmeDigits);
  EXPECT_NEAR(arcs[1].end[0], -0.894, kReadmeDigits);
  EXPECT_NEAR(arcs[1].end[1], 0.0, kReadmeDigits);
}

TEST(Atrm, ReportsTheBestSampledExpansionWhenLaterOnesCannotGrow) {
  // K_p = 20: A = −9.6 ± 1.9i is close to a repeated eigenvalue, the closed forms of degrees
  // 14..22 cancel badly and no t > 0 passes their level check. The degree-10 expansion passes
  // it on its own; the result must be it or a better one, and the prover certifies it.
  const GflModel model = table_vi_with(&Params::Kp, 20.0);
  AtrmOptions up_to_10;
  up_to_10.degrees = {6, 10};
  up_to_10.certify = false;
  const AtrmResult ten = atrm(model, up_to_10);
  ASSERT_TRUE(ten.expansions.back().sampled);
  const double ecct10 = *ten.expansions.back().ecct;

  const AtrmResult r = atrm(model);
  ASSERT_TRUE(r.sampled);
  EXPECT_TRUE(r.certified) << r.certificate->proof.message;
  ASSERT_TRUE(r.best);
  const AtrmExpansion& best = r.reported();
  EXPECT_TRUE(best.sampled);
  EXPECT_GE(best.degree, 10);
  EXPECT_GE(*best.ecct, ecct10);
  // Sampled independently: the full level check of the reported V reaches k0.
  const CriticalLevelResult check = critical_level(graded(best.V), post_fault_field(model));
  ASSERT_TRUE(check.c && check.verified) << check.message;
  EXPECT_GE(*check.c, r.k0);
  const double cct = *real_cct(gfl_scenario(model)).cct;
  EXPECT_LE(*best.ecct, cct);
  EXPECT_TRUE(r.conservative);
  // No expansion is better than the reported one, and each says what stopped its growth.
  for (const auto& x : r.expansions) {
    if (x.sampled) {
      EXPECT_LE(*x.ecct, *best.ecct) << "N " << x.degree;
    } else {
      EXPECT_NE(x.reason.find("level check failed"), std::string::npos);
    }
    EXPECT_NE(x.t_s_reason.find("level check failed"), std::string::npos) << x.t_s_reason;
  }
  EXPECT_GT(r.expansions.back().closed_form_residual, 1e-6);
}

TEST(Atrm, AnExpansionThatCannotGrowKeepsItsStartExactly) {
  const GflModel model = table_vi_with(&Params::Kp, 20.0);
  AtrmOptions o;
  o.degrees = {6, 10, 14};
  o.estimate_cct = false;
  o.certify = false;
  const AtrmResult r = atrm(model, o);
  const AtrmExpansion &ten = r.expansions[1], &fourteen = r.expansions[2];
  ASSERT_EQ(fourteen.t_used, 0.0);
  for (int i = 0; i <= 14; ++i)
    for (int j = 0; i + j <= 14; ++j)
      EXPECT_EQ(fourteen.V.at(i, j), i + j <= 10 ? ten.V.at(i, j) : 0.0) << i << "," << j;
}

// Issue 21: at K_p = 5 `atrm` said certified while `certify --method atrm` could not decide boxes
// next to the SEP. Now the prover certifies the region {V ≤ k0}, and its eCCT is conservative
// against the real CCT simulated here.
TEST(Atrm, Kp5RegionIsCertifiedByTheProver) {
  const GflModel model = table_vi_with(&Params::Kp, 5.0);
  const AtrmResult r = atrm(model);
  ASSERT_TRUE(r.sampled);
  ASSERT_TRUE(r.certificate);
  EXPECT_EQ(r.certificate->decision, CertifyDecision::kCertified) << r.certificate->proof.message;
  EXPECT_TRUE(r.certified);
  EXPECT_EQ(r.certificate->level, r.k0);
  const double cct = *real_cct(gfl_scenario(model)).cct;
  ASSERT_TRUE(r.reported().ecct);
  EXPECT_LE(*r.reported().ecct, cct);
  EXPECT_TRUE(r.conservative);
}

TEST(Atrm, RefusesALevelAtOrAboveTheStartFunctionsCriticalLevel) {
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.k0 = 50.0;
  o.degrees = {4};
  try {
    atrm(model, o);
    FAIL() << "k0 above the start's level accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("critical level"), std::string::npos) << e.what();
  }
}

TEST(Atrm, RejectsBadOptions) {
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.degrees = {8, 4};
  EXPECT_THROW(atrm(model, o), Error);
  o.degrees = {1};
  EXPECT_THROW(atrm(model, o), Error);
  o.degrees = {4};
  o.v0 = std::array<double, 3>{1.0, 0.0, -1.0};
  o.k0 = 0.8;
  EXPECT_THROW(atrm(model, o), Error);
  o.v0 = std::array<double, 3>{1.0, 0.0, 0.01};
  o.k0.reset();
  EXPECT_THROW(atrm(model, o), Error);
}

TEST(Atrm, RefusesNonFiniteInputsNamingTheField) {
  const GflModel model = model_with_rf(1.0);
  struct Case {
    std::array<double, 3> v0;
    double k0;
    const char* field;
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (const Case& c : {Case{{1e308, 0, 1e308}, 0.8, "v0"}, Case{{inf, 0, 1}, 0.8, "v0"},
                        Case{{1, std::nan(""), 1}, 0.8, "v0"}, Case{{1, 0, 0.01}, inf, "k0"}}) {
    AtrmOptions o;
    o.degrees = {4};
    o.v0 = c.v0;
    o.k0 = c.k0;
    try {
      atrm(model, o);
      ADD_FAILURE() << "accepted v0 " << c.v0[0] << "," << c.v0[1] << "," << c.v0[2];
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("atrm: ") + c.field), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace lyapkit
