// ATRM for model files (solvers/methods/atrm_n.h): on the 3-state LPF PLL the reported region is
// checked with the test's own dynamics (V̇ < 0 inside, every sampled point settles on the SEP by the
// test's own integration), the first expansion obeys ATRM's defining relation V_t = V0∘Φ_t near
// the origin, and eCCT is conservative by the test's own fault simulation; the SMIB estimate is
// certified and conservative by its own integration; bad options throw.
#include "solvers/methods/atrm_n.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "lib/error.h"
#include "lib/gfl/model.h"
#include "lib/lyapunov_region.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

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
void expect_proved_verdicts(const AtrmAssessmentN& a) {
  ASSERT_TRUE(a.certificate);
  const CertifyResult& c = *a.certificate;
  EXPECT_EQ(a.certified, c.decision == CertifyDecision::kCertified);
  EXPECT_EQ(a.conservative, a.certified && a.ecct && a.ecct->conservative);
  if (c.decision == CertifyDecision::kCertified) return;
  const std::string word = decision_name(c.decision);
  EXPECT_EQ(c.proof.message.rfind(word + ": ", 0), 0u) << c.proof.message;
  EXPECT_EQ(c.counterexample.has_value(), c.decision == CertifyDecision::kRefuted);
}

AtrmNOptions fast_options() {
  AtrmNOptions o;
  o.degrees = {4, 6};
  return o;
}

TEST(AtrmN, ThreeStateRegionIsALyapunovRegionWhosePointsSettle) {
  const ModelFile model = load("gfl_pll_lpf");
  const AtrmNResult r = atrm_n(model, fast_options());
  ASSERT_TRUE(r.sampled) << r.reported().reason;
  EXPECT_TRUE(r.sound_start);
  const AtrmExpansionN& x = r.reported();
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

TEST(AtrmN, FirstExpansionIsTheStartComposedWithTheFlow) {
  const ModelFile model = load("gfl_pll_lpf");
  const AtrmNResult r = atrm_n(model, fast_options());
  const AtrmExpansionN& first = r.expansions.front();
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

TEST(AtrmN, ThreeStateEcctIsBelowTheCctByOwnSimulation) {
  const ModelFile model = load("gfl_pll_lpf");
  const AtrmNResult r = atrm_n(model, fast_options());
  ZubovAssessmentNOptions o;
  o.reference.count = 200;
  const AtrmAssessmentN a = assess_atrm(model, r, o);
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

TEST(AtrmN, SmibEcctIsBelowTheCctByOwnSimulation) {
  const ModelFile model = load("smib");
  const AtrmNResult r = atrm_n(model, fast_options());
  ASSERT_TRUE(r.sampled) << r.reported().reason;
  ZubovAssessmentNOptions o;
  o.reference.count = 200;
  const AtrmAssessmentN a = assess_atrm(model, r, o);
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

TEST(AtrmN, RejectsInvalidOptions) {
  const ModelFile model = load("smib");
  const auto refused = [&](const std::function<void(AtrmNOptions&)>& change,
                           const std::string& what) {
    AtrmNOptions o = fast_options();
    change(o);
    test::expect_error([&] { atrm_n(model, o); }, what);
  };
  refused([](AtrmNOptions& o) { o.degrees = {}; }, "atrm: degrees");
  refused([](AtrmNOptions& o) { o.degrees = {6, 4}; }, "must not decrease");
  refused([](AtrmNOptions& o) { o.degrees = {31}; }, "degrees must be 2..30");
  refused([](AtrmNOptions& o) { o.v0 = {1, 0}; }, "v0 takes the 3 coefficients");
  refused([](AtrmNOptions& o) { o.v0 = {1, 0, 0.01}; }, "v0 needs k0");
  refused(
      [](AtrmNOptions& o) {
        o.v0 = {1, 3, 1};
        o.k0 = 0.1;
      },
      "v0 must be a finite positive definite");
  refused([](AtrmNOptions& o) { o.start_q = {1, 0, -1}; }, "start_q must be");
  refused([](AtrmNOptions& o) { o.k0 = std::nan(""); }, "k0 must be a finite number");
  refused([](AtrmNOptions& o) { o.k0 = -1; }, "k0 must be a finite number");
  refused([](AtrmNOptions& o) { o.margin = 0; }, "margin must be in (0, 1)");
  refused([](AtrmNOptions& o) { o.t_max = 0; }, "atrm: t_max");
  refused([](AtrmNOptions& o) { o.growth = std::nan(""); }, "atrm: growth");
  refused([](AtrmNOptions& o) { o.search_level.directions = 0; }, "directions");
  refused([](AtrmNOptions& o) { o.k0 = 1e6; }, "at or above the start function's critical level");
}

}  // namespace
}  // namespace lyapkit
