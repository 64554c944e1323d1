// The Zubov region (lib/lyapunov_region.h) against the truth: the exact TRM domain and
// simulation (every state it accepts settles on the SEP), the far-away valleys and dips where
// the truncated V falls below c (or below 0) rejected; and the segment test against a dense
// sampling of the segment.
#include "lib/lyapunov_region.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "lib/gfl/gfl_system.h"
#include "lib/poly/two_variable_internal.h"
#include "lib/units.h"
#include "solvers/domain/trm.h"
#include "solvers/flow/classify.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "symbolic/model/model_file.h"
#include "tests/flow_fixtures.h"

namespace lyapkit {
namespace {

// The built-in GFL's region of V at c: x1 = δ − δ_s wrapped with period 2π, x2 = ω, the level
// search's box domain.
LyapunovRegion gfl_region(const Polynomial& V, double c, double sep_delta) {
  return {V,
          c,
          Eigen::Vector2d(sep_delta, 0.0),
          {2 * kPi, std::nullopt},
          box_domain(kLevelDeltaMax, kLevelOmegaMax)};
}

TEST(LyapunovRegion, IsInsideTheExactDomainAndRejectsFarValleys) {
  const GflModel model{Params{}};
  const ZubovLyapunov zubov =
      build_zubov_lyapunov(gfl_scenario(model), {}, "test");  // M = 16, φ = (1, 0, 0.05)
  ASSERT_TRUE(zubov.level.verified);
  const LyapunovRegion region = gfl_region(zubov.zu.V, *zubov.level.c, model.sep_delta());
  const StabilityDomain domain = trm(gfl_scenario(model));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> dx(-kPi, kPi), w(-40.0, 40.0);
  int inside = 0, valleys = 0;
  for (int k = 0; k < 20000; ++k) {
    const double delta = model.sep_delta() + dx(rng), omega = w(rng);
    if (region.contains(Eigen::Vector2d(delta, omega))) {
      ++inside;
      EXPECT_TRUE(domain.contains({delta, omega})) << delta << ", " << omega;
    } else if (region.value(Eigen::Vector2d(delta, omega)) <= region.c &&
               !domain.contains({delta, omega})) {
      ++valleys;  // V ≤ c, yet outside the true domain: a plain sublevel test would be wrong
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(valleys, 0);
}

TEST(LyapunovRegion, WrapsTheAngleToMinusPiPi) {
  EXPECT_NEAR(shifted_coordinate(1.0 + kPi, 1.0, 2 * kPi), kPi, 1e-15);
  EXPECT_NEAR(shifted_coordinate(1.0 + kPi + 1e-9, 1.0, 2 * kPi), -kPi + 1e-9, 1e-12);
  EXPECT_NEAR(shifted_coordinate(1.0 + 0.5 + 4 * kPi, 1.0, 2 * kPi), 0.5, 1e-14);
  EXPECT_DOUBLE_EQ(shifted_coordinate(5.0, 1.0, std::nullopt), 4.0);
}

// The extreme of p on [0, 1]: 10001 samples, each interior local extreme of the samples then
// refined by golden section (a smooth p has a quadratic extreme there).
double extreme(const std::function<double(double)>& p, bool maximum) {
  constexpr int kSamples = 10000;
  const double sign = maximum ? 1 : -1;
  std::vector<double> v(kSamples + 1);
  for (int k = 0; k <= kSamples; ++k) v[k] = sign * p(static_cast<double>(k) / kSamples);
  double best = *std::max_element(v.begin(), v.end());
  for (int k = 1; k < kSamples; ++k) {
    if (v[k] < v[k - 1] || v[k] < v[k + 1]) continue;
    double a = (k - 1.0) / kSamples, b = (k + 1.0) / kSamples;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 60; ++it) {
      const double x1 = b - g * (b - a), x2 = a + g * (b - a);
      (sign * p(x1) > sign * p(x2) ? b : a) = sign * p(x1) > sign * p(x2) ? x2 : x1;
    }
    best = std::max(best, sign * p(0.5 * (a + b)));
  }
  return sign * best;
}

TEST(SegmentVerdict, AgreesWithADenseSamplingOfTheSegment) {
  // Random p(s) = Σ v_m s^m, m = 2..12, with large higher coefficients (peaks above c and dips
  // below 0 inside the segment), against max p ≤ c and min p(s)/s² > 0 from extreme() where
  // both margins exceed 1e-6 (closer calls are left to rounding).
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<int> degree(2, 12);
  std::normal_distribution<double> big(0.0, 3.0);
  std::uniform_real_distribution<double> quadratic(0.2, 2.0), level(0.1, 3.0);
  int inside = 0, above = 0, dips = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const int m = degree(rng);
    std::vector<double> v(static_cast<size_t>(m + 1), 0.0);
    v[2] = quadratic(rng);
    for (int i = 3; i <= m; ++i) v[static_cast<size_t>(i)] = big(rng);
    const double c = level(rng);
    const auto p = [&](double s) {
      double r = 0;
      for (int i = m; i >= 0; --i) r = r * s + v[static_cast<size_t>(i)];
      return r;
    };
    const auto q = [&](double s) {
      double r = 0;
      for (int i = m; i >= 2; --i) r = r * s + v[static_cast<size_t>(i)];
      return r;
    };
    const double pmax = extreme(p, true), qmin = extreme(q, false);
    if (std::abs(pmax - c) < 1e-6 || std::abs(qmin) < 1e-6) continue;
    const bool truth = pmax <= c && qmin > 0;
    const SegmentVerdict verdict = segment_verdict(v, c);
    EXPECT_EQ(verdict == SegmentVerdict::kInside, truth)
        << "trial " << trial << ": max p " << pmax << " vs c " << c << ", min q " << qmin;
    EXPECT_NE(verdict, SegmentVerdict::kUndecided) << "trial " << trial;
    inside += truth;
    above += pmax > c;
    dips += qmin <= 0 && pmax <= c;
  }
  EXPECT_GT(inside, 150);
  EXPECT_GT(above, 150);
  EXPECT_GT(dips, 50);  // V dips below 0 while staying below c: only the V > 0 test rejects
}

// The GFL settings of issue 21 whose quoted state the sampled region accepted although it
// settles one pole away or never: each setting's region rejects its state, and every one of
// 3000 states over δ − δ_s ∈ [−4, 8] rad, ω ∈ [−60, 60] rad/s that it accepts settles on the
// SEP itself when simulated from δ read modulo 2π (solvers/flow/classify.h).
TEST(LyapunovRegion, GflSettingsOfIssue21AcceptOnlyStatesThatSettle) {
  struct Setting {
    int degree;
    std::vector<double> phi;
    double xc;
    Eigen::Vector2d quoted;
  };
  const Setting settings[] = {{20, {1.0, 0.0, 0.05}, 0.36, {3.45, -3.85}},
                              {16, {1.0, 0.0, 0.5}, 0.36, {0.95, -45.0}},
                              {18, {1.0, 0.0, 0.05}, 0.36, {-2.5087, 19.0608}},
                              {12, {1.0, 0.0, 0.05}, 0.24, {-2.7959, 19.9842}}};
  for (const Setting& setting : settings) {
    Params params;
    params.Xc = setting.xc;
    const GflModel model{params};
    ZubovLyapunovOptions zo;
    zo.degree = setting.degree;
    zo.phi = setting.phi;
    const ZubovLyapunov zubov = build_zubov_lyapunov(gfl_scenario(model), zo, "test");
    ASSERT_TRUE(zubov.level.c) << zubov.level.message;
    const LyapunovRegion region = gfl_region(zubov.zu.V, *zubov.level.c, model.sep_delta());
    EXPECT_FALSE(region.contains(setting.quoted))
        << "M = " << setting.degree << ": (" << setting.quoted.transpose() << ")";
    std::mt19937_64 rng(setting.degree);
    std::uniform_real_distribution<double> dx(-4.0, 8.0), w(-60.0, 60.0);
    int accepted = 0;
    for (int k = 0; k < 3000; ++k) {
      const double delta = model.sep_delta() + dx(rng), omega = w(rng);
      if (!region.contains(Eigen::Vector2d(delta, omega))) continue;
      ++accepted;
      const double start =
          model.sep_delta() + shifted_coordinate(delta, model.sep_delta(), 2 * kPi);
      const Outcome fate = test::classify_post_fault(model, {start, omega});
      EXPECT_TRUE(fate.settled && fate.sep_index == 0)
          << "M = " << setting.degree << ": (" << delta << ", " << omega << ") accepted, "
          << fate.reason << ", SEP " << fate.sep_index;
    }
    EXPECT_GT(accepted, 50) << "M = " << setting.degree;
  }
}

std::string model_path(const std::string& name) {
  return std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml";
}

// States of a 2-state model file: uniform in the box sep ± half, then far ones (|x_i| up to
// 1e6 relative to the SEP, log-uniform, both signs), then `quoted`.
std::vector<Eigen::VectorXd> model_states(const Eigen::VectorXd& sep, const Eigen::Vector2d& half,
                                          const std::vector<Eigen::Vector2d>& quoted) {
  std::mt19937_64 rng(2121);
  std::uniform_real_distribution<double> u(-1.0, 1.0), exponent(1.0, 6.0);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < 6000; ++k)
    out.push_back(sep + Eigen::Vector2d(half[0] * u(rng), half[1] * u(rng)));
  for (int k = 0; k < 1000; ++k) {
    Eigen::Vector2d far(u(rng) * half[0], std::copysign(std::pow(10.0, exponent(rng)), u(rng)));
    if (k % 2) std::swap(far[0], far[1]);
    out.push_back(sep + far);
  }
  for (const Eigen::Vector2d& x : quoted) out.push_back(x);
  return out;
}

// Issue 21: every state the region (sampled level, segment test) of V^(16) of smib and
// vanderpol accepts settles on its SEP when simulated from it (periodic states read modulo
// their period, as the region reads them); the states the issue quotes (V above c on the segment, V
// far below 0, far outside the level's domain) are rejected, by the region and by the header's
// decision.
void expect_accepted_states_settle(const std::string& name, const Eigen::Vector2d& half,
                                   const std::vector<Eigen::Vector2d>& quoted, int min_accepted) {
  const ModelFile model = ModelFile::load(model_path(name));
  const ZubovLyapunovOptions zo;
  const ZubovLyapunov build = build_zubov_lyapunov(model.scenario(), zo, "test");
  ASSERT_TRUE(build.level.c && build.level.verified) << build.level.message;
  const FaultScenario& scenario = model.scenario();
  const System& post = scenario.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = scenario.post_fault_equilibrium();
  std::vector<std::optional<double>> periods;
  for (const StateInfo& s : post.states()) periods.push_back(s.period);
  const LyapunovRegion region{build.zu.V, *build.level.c, sep, periods,
                              level_domain(build.zu.V, zo.level_search(model.scenario()).radius)};
  const EvaluatorSpec spec = zubov_evaluator_spec(model, build, zo);
  int accepted = 0;
  for (const Eigen::VectorXd& x : model_states(sep, half, quoted)) {
    const bool inside = region.contains(x);
    EXPECT_EQ(evaluator_is_inside(spec, CodegenPrecision::kDouble, x), inside)
        << name << " (" << x[0] << ", " << x[1] << ")";
    if (!inside) continue;
    ++accepted;
    // Simulated from the state read modulo the periods (the dynamics are periodic in them): it
    // must settle on the SEP itself.
    const Eigen::VectorXd y = shifted_state(x, sep, periods);
    const Outcome fate = classify(post, sep, sep + y);
    ASSERT_TRUE(fate.settled) << name << ": (" << x[0] << ", " << x[1] << ") accepted, "
                              << fate.reason;
    for (const int shift : fate.shifts)
      EXPECT_EQ(shift, 0) << name << " (" << x[0] << ", " << x[1] << ")";
  }
  EXPECT_GE(accepted, min_accepted) << name;
  for (const Eigen::Vector2d& x : quoted) {
    EXPECT_FALSE(region.contains(x)) << name << " (" << x[0] << ", " << x[1] << ")";
    EXPECT_FALSE(evaluator_is_inside(spec, CodegenPrecision::kDouble, x))
        << name << " (" << x[0] << ", " << x[1] << ")";
  }
}

TEST(LyapunovRegion, SmibAcceptsOnlyStatesThatSettleAndNoFarOnes) {
  // (δ_s, 5000): V on the segment reaches 1.027 > c = 0.720; |ω| in [2e3, 1e6] was accepted.
  const double sep = ModelFile::load(model_path("smib")).scenario().post_fault_equilibrium()[0];
  expect_accepted_states_settle("smib", {6.0, 15.0},
                                {{sep, 5000.0}, {sep, 2e3}, {sep, -2e3}, {sep, 1e6}}, 500);
}

TEST(LyapunovRegion, VanDerPolAcceptsOnlyStatesThatSettleAndNoFarOnes) {
  // V = −6605 at the first (its trajectory reaches |x| = 100 at t = 1.19 s); the second far
  // outside the level's domain.
  expect_accepted_states_settle("vanderpol", {4.0, 4.0},
                                {{2.8149208734124187, 0.6260585432884449}, {-1e4, 3e4}}, 500);
}

}  // namespace
}  // namespace lyapkit
