// ATRM (solvers/methods/atrm.h). The built-in GFL: Table IV (the sound default is certified and
// conservative and beats the paper's 8 % at every fault resistance), the expansions' growth, t_s,
// the paper's start (refuted, V̇0 > 0 on two arcs of its ellipse), the fallback when an expansion
// cannot grow, and refused inputs. Model files: on the 3-state LPF PLL the reported region is
// checked with the test's own dynamics (V̇ < 0 inside, every sampled point settles on the SEP by
// the test's own integration), the first expansion obeys ATRM's defining relation V_t = V0∘Φ_t
// near the origin, and eCCT is conservative by the test's own fault simulation; the SMIB estimate
// is certified and conservative by its own integration; bad options throw.
#include "solvers/methods/atrm.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <string>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/gfl/model.h"
#include "lib/lyapunov_region.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/certify/certify.h"
#include "solvers/flow/cct.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/atrm_2d_internal.h"
#include "symbolic/model/model_file.h"
#include "tests/expect_error.h"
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
    const AtrmResult r = atrm(gfl_scenario(model));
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
  const AtrmResult r = atrm(gfl_scenario(model), o);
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
  const AtrmResult r = atrm(gfl_scenario(model), o);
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
  o.v0 = {1.0, 0.0, 0.01};
  o.k0 = 0.8;
  o.degrees = {4, 8, 12};
  const AtrmResult r = atrm(gfl_scenario(model), o);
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
  const Polynomial2 V = dense2(r.reported().V, "test");
  EXPECT_LE(V.value(x[0], x[1]), r.k0);
  EXPECT_GT(V.gradient(x[0], x[1]).dot(post_fault_field(gfl_scenario(model))(x)), 0);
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
  const auto arcs = internal::positive_vdot_arcs(V0, 0.8, post_fault_field(gfl_scenario(model)));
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
  const AtrmResult ten = atrm(gfl_scenario(model), up_to_10);
  ASSERT_TRUE(ten.expansions.back().sampled);
  const double ecct10 = *ten.expansions.back().ecct;

  const AtrmResult r = atrm(gfl_scenario(model));
  ASSERT_TRUE(r.sampled);
  EXPECT_TRUE(r.certified) << r.certificate->proof.message;
  ASSERT_TRUE(r.best);
  const AtrmExpansion& best = r.reported();
  EXPECT_TRUE(best.sampled);
  EXPECT_GE(best.degree, 10);
  EXPECT_GE(*best.ecct, ecct10);
  // Sampled independently: the full level check of the reported V reaches k0.
  const CriticalLevelResult check = critical_level(best.V, post_fault_field(gfl_scenario(model)));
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
  const AtrmResult r = atrm(gfl_scenario(model), o);
  const AtrmExpansion &ten = r.expansions[1], &fourteen = r.expansions[2];
  ASSERT_EQ(fourteen.t_used, 0.0);
  for (int i = 0; i <= 14; ++i)
    for (int j = 0; i + j <= 14; ++j)
      EXPECT_EQ(fourteen.V.at({i, j}), i + j <= 10 ? ten.V.at({i, j}) : 0.0) << i << "," << j;
}

// Issue 21: at K_p = 5 `atrm` said certified while `certify --method atrm` could not decide boxes
// next to the SEP. Now the prover certifies the region {V ≤ k0}, and its eCCT is conservative
// against the real CCT simulated here.
TEST(Atrm, Kp5RegionIsCertifiedByTheProver) {
  const GflModel model = table_vi_with(&Params::Kp, 5.0);
  const AtrmResult r = atrm(gfl_scenario(model));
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
    o.v0 = {c.v0.begin(), c.v0.end()};
    o.k0 = c.k0;
    try {
      atrm(gfl_scenario(model), o);
      ADD_FAILURE() << "accepted v0 " << c.v0[0] << "," << c.v0[1] << "," << c.v0[2];
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("atrm: ") + c.field), std::string::npos)
          << e.what();
    }
  }
}

using State = Eigen::VectorXd;
using Field = std::function<State(const State&)>;

ModelFile load(const std::string& name) {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
}

// The LPF PLL of models/gfl_pll_lpf.toml written out from the GFL network of lib/gfl/model.h (Table
// VI, R_f = 1 ohm), independently of the model file's parser: δ̇ = ω, T_f u̇_f = U_cq(δ) − u_f,
// ω̇ = K_p u̇_f + K_i u_f.
Field lpf_field(Stage stage) {
  const StageModel s = make_stage(Params{}, stage);
  constexpr double kTf = 0.01;  // s, the file's T_f
  return [s](const State& x) {
    const double duf = (s.ucq(x[0]) - x[2]) / kTf;
    return State((State(3) << x[1], s.Kp * duf + s.Ki * x[2], duf).finished());
  };
}

// The SMIB of models/smib.toml: M δ̈ = P_m − P_max sin δ − D δ̇.
Field smib_field(double pmax) {
  return [pmax](const State& x) {
    return State((State(2) << x[1], (0.9 - pmax * std::sin(x[0]) - 0.15 * x[1]) / 0.1).finished());
  };
}

State rk4(const Field& f, State x, double duration, double h) {
  const int steps = static_cast<int>(std::ceil(duration / h));
  h = duration / steps;
  for (int k = 0; k < steps; ++k) {
    const State k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2), k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

// RK4 steps: 2e-4 s resolves the LPF's fastest mode (about −100 /s: h·|λ| = 0.02).
constexpr double kStep = 2e-4;
constexpr double kSettleTime = 20.0;  // s: the slowest post-fault mode decays by far more than 1e6
constexpr double kSettled = 1e-4;     // |x − SEP| after kSettleTime

bool settles(const Field& post, const State& x0, const State& sep) {
  const State x = rk4(post, x0, kSettleTime, kStep);
  return (x - sep).norm() < kSettled;
}

// Points of the region {V ≤ k0} (star-shaped part about the SEP): on `rays` random directions
// (scaled by the box), fractions 0.3, 0.6, 0.95 of the way to the region's edge.
std::vector<State> points_inside(const LyapunovRegion& region, const State& scale, int rays) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  std::vector<State> out;
  for (int k = 0; k < rays; ++k) {
    State u(scale.size());
    for (int i = 0; i < u.size(); ++i) u[i] = g(rng) * scale[i];
    double lo = 0, hi = 1;  // the edge along u, bisected (u is scaled to lie beyond it)
    while (region.contains(region.equilibrium + hi * u)) hi *= 2;
    for (int b = 0; b < 40; ++b) {
      const double mid = 0.5 * (lo + hi);
      (region.contains(region.equilibrium + mid * u) ? lo : hi) = mid;
    }
    for (double s : {0.3, 0.6, 0.95}) out.push_back(region.equilibrium + s * lo * u);
  }
  return out;
}

// The verdicts rest on the prover (n ≤ 3 states): certified is its decision, conservative needs
// it, and what it did not prove is said as "not decided" or "refuted" (with a counterexample).
void expect_proved_verdicts(const AtrmResult& a) {
  ASSERT_TRUE(a.certificate);
  const CertifyResult& c = *a.certificate;
  EXPECT_EQ(a.certified, c.decision == CertifyDecision::kCertified);
  EXPECT_EQ(a.conservative, a.certified && a.ecct && a.ecct->conservative);
  if (c.decision == CertifyDecision::kCertified) return;
  const std::string word = decision_name(c.decision);
  EXPECT_EQ(c.proof.message.rfind(word + ": ", 0), 0u) << c.proof.message;
  EXPECT_EQ(c.counterexample.has_value(), c.decision == CertifyDecision::kRefuted);
}

AtrmOptions fast_options() {
  AtrmOptions o;
  o.degrees = {4, 6};
  return o;
}

TEST(AtrmModelFile, ThreeStateRegionIsALyapunovRegionWhosePointsSettle) {
  const ModelFile model = load("gfl_pll_lpf");
  const AtrmResult r = atrm(model.scenario(), fast_options());
  ASSERT_TRUE(r.sampled) << r.reported().reason;
  EXPECT_TRUE(r.sound_start);
  const AtrmExpansion& x = r.reported();
  EXPECT_TRUE(x.check.verified);
  EXPECT_GE(*x.check.c, r.k0);
  const State sep = model.scenario().post_fault_equilibrium();
  const Field post = lpf_field(Stage::kPostFault);
  EXPECT_LT(post(sep).norm(), 1e-9);  // the file's SEP is the test's equilibrium
  const LyapunovRegion region{x.V, r.k0, sep, {}, level_domain(x.V, kLevelRadius)};
  const auto points = points_inside(region, State((State(3) << 1.0, 100.0, 10.0).finished()), 20);
  for (const State& p : points) {
    // V̇ by a central difference along the test's own field (not the library's gradient).
    const State v = post(p);
    constexpr double kH = 1e-7;  // s
    const double vdot = (region.value(p + kH * v) - region.value(p - kH * v)) / (2 * kH);
    EXPECT_LT(vdot, 0.0) << p.transpose();
    EXPECT_TRUE(settles(post, p, sep)) << p.transpose();
  }
}

TEST(AtrmModelFile, FirstExpansionIsTheStartComposedWithTheFlow) {
  const ModelFile model = load("gfl_pll_lpf");
  const AtrmResult r = atrm(model.scenario(), fast_options());
  const AtrmExpansion& first = r.expansions.front();
  ASSERT_GT(first.t_used, 0.0);
  const State sep = model.scenario().post_fault_equilibrium();
  const Field post = lpf_field(Stage::kPostFault);
  // Near the origin the degree-N truncation error of V_t = V0∘Φ_t is O(|x|^(N+1)): on
  // {V0 = 1e-4 k0} (1 % of the start region's size) it is about 1e-2^(N−1) of V.
  constexpr double kRelation = 1e-4;
  const LyapunovRegion start{r.V0, r.k0, sep, {}, level_domain(r.V0, kLevelRadius)};
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int k = 0; k < 20; ++k) {
    State u = (State(3) << g(rng), 100 * g(rng), 10 * g(rng)).finished();
    u *= std::sqrt(1e-4 * r.k0 / r.V0.value(u));
    const State flowed = rk4(post, sep + u, first.t_used, 1e-5);
    const double want = r.V0.value(flowed - sep), got = first.V.value(u);
    EXPECT_NEAR(got, want, kRelation * want) << u.transpose();
  }
}

TEST(AtrmModelFile, ThreeStateEcctIsBelowTheCctByOwnSimulation) {
  const ModelFile model = load("gfl_pll_lpf");
  AtrmOptions o = fast_options();
  o.reference.count = 200;
  const AtrmResult a = atrm(model.scenario(), o);
  ASSERT_TRUE(a.ecct && a.ecct->ecct && a.ecct->cct);
  EXPECT_TRUE(a.sampled);
  expect_proved_verdicts(a);
  EXPECT_LE(*a.ecct->ecct, *a.ecct->cct);
  EXPECT_TRUE(a.coverage.value) << a.coverage.note;
  // A fault lasting the eCCT, simulated here: from the pre-fault SEP (the same as post-fault),
  // fault-on dynamics, then post-fault; the LPF states are continuous (no jump). It settles.
  const State sep = model.scenario().post_fault_equilibrium();
  const State cleared = rk4(lpf_field(Stage::kFault), sep, *a.ecct->ecct, kStep);
  EXPECT_TRUE(settles(lpf_field(Stage::kPostFault), cleared, sep));
}

TEST(AtrmModelFile, SmibEcctIsBelowTheCctByOwnSimulation) {
  const ModelFile model = load("smib");
  AtrmOptions o = fast_options();
  o.reference.count = 200;
  const AtrmResult a = atrm(model.scenario(), o);
  ASSERT_TRUE(a.sampled) << a.reported().reason;
  ASSERT_TRUE(a.ecct && a.ecct->ecct && a.ecct->cct);
  expect_proved_verdicts(a);
  EXPECT_LE(*a.ecct->ecct, *a.ecct->cct);
  const State pre = (State(2) << std::asin(0.9 / 2.0), 0.0).finished();
  const State cleared = rk4(smib_field(0.4), pre, *a.ecct->ecct, kStep);
  EXPECT_TRUE(settles(smib_field(2.0), cleared, pre));
  // The real CCT brackets the test's own integration: just after it, the machine slips.
  const State late = rk4(smib_field(0.4), pre, *a.ecct->cct * 1.01, kStep);
  EXPECT_FALSE(settles(smib_field(2.0), late, pre));
}

// A scenario ATRM runs on: the built-in GFL converter (R_f = 1 ohm) or a model file's, with a
// start form of its size (graded coefficients of x_i x_j) and one that is not positive definite.
struct AtrmModel {
  std::string name;  // "gfl": the built-in
  std::vector<double> unit, indefinite;
};

class AtrmModels : public ::testing::TestWithParam<AtrmModel> {};

TEST_P(AtrmModels, RejectsInvalidOptions) {
  const AtrmModel& m = GetParam();
  const bool gfl = m.name == "gfl";
  const std::optional<ModelFile> file = gfl ? std::nullopt : std::optional(load(m.name));
  const FaultScenario scenario = gfl ? gfl_scenario(model_with_rf(1.0)) : file->scenario();
  // No degrees: the model's default expansions.
  EXPECT_EQ(AtrmOptions{}.degrees_for(scenario),
            gfl ? AtrmOptions::kBuiltinDegrees : AtrmOptions::kModelDegrees);
  const auto refused = [&](const std::function<void(AtrmOptions&)>& change,
                           const std::string& what) {
    AtrmOptions o = fast_options();
    change(o);
    test::expect_error([&] { atrm(scenario, o); }, what);
  };
  refused([](AtrmOptions& o) { o.degrees = {6, 4}; }, "must not decrease");
  refused([](AtrmOptions& o) { o.degrees = {1}; }, "degrees must be 2..30");
  refused([](AtrmOptions& o) { o.degrees = {31}; }, "degrees must be 2..30");
  refused(
      [](AtrmOptions& o) {
        o.v0 = {1, 0};
      },
      fmt::format("v0 takes the {} coefficients", m.unit.size()));
  refused([&](AtrmOptions& o) { o.v0 = m.unit; }, "v0 needs k0");
  refused(
      [&](AtrmOptions& o) {
        o.v0 = m.indefinite;
        o.k0 = 0.1;
      },
      "v0 must be a finite positive definite");
  refused([&](AtrmOptions& o) { o.start_q = m.indefinite; },
          gfl ? "start_q is for a model file" : "start_q must be");
  refused([](AtrmOptions& o) { o.k0 = std::nan(""); }, "k0 must be a finite number");
  refused([](AtrmOptions& o) { o.k0 = -1; }, "k0 must be a finite number");
  refused([](AtrmOptions& o) { o.margin = 0; }, "margin must be in (0, 1)");
  refused([](AtrmOptions& o) { o.t_max = 0; }, "atrm: t_max");
  refused([](AtrmOptions& o) { o.growth = std::nan(""); }, "atrm: growth");
  refused([](AtrmOptions& o) { o.search_level.directions = 0; }, "atrm: search_level: directions");
  refused([](AtrmOptions& o) { o.k0 = 1e6; }, "at or above the start function's critical level");
}

INSTANTIATE_TEST_SUITE_P(
    Models, AtrmModels,
    ::testing::Values(AtrmModel{"gfl", {1, 0, 0.01}, {1, 3, 1}},
                      AtrmModel{"smib", {1, 0, 0.01}, {1, 3, 1}},
                      AtrmModel{"vanderpol", {1, 0, 1}, {1, 3, 1}},
                      AtrmModel{"gfl_pll_lpf", {1, 0, 0, 1, 0, 1}, {1, 0, 0, -1, 0, 1}}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace lyapkit
