// The default header's decision never accepts a state that slips (SPEC §7: NAME_is_inside is the
// certified region). For the settings where the sampled region used to accept states that settle
// a pole away or never settle, every state the certified decision accepts among ≥ 20 000 states
// of a wide box is simulated, and each must settle on the SEP of its own 2π period. The truth is
// the simulation (classify), not the prover.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "lib/gfl/gfl_system.h"
#include "lib/gfl/model.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/domain/reference_domain.h"
#include "solvers/flow/classify.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "symbolic/model/model_file.h"
#include "tests/flow_fixtures.h"

namespace lyapkit {
namespace {

// Points of the Halton sequence in [0, 1)^dims (bases 2, 3, 5): evenly spread, reproducible.
double halton(int index, int base) {
  double f = 1, r = 0;
  for (int i = index; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}
constexpr int kBases[] = {2, 3, 5};

// The paper's box of the issue: δ ∈ [−4, 8] rad, ω ∈ [−60, 60] rad/s.
constexpr int kSamples = 20000;
constexpr double kDeltaLo = -4, kDeltaHi = 8, kOmegaLo = -60, kOmegaHi = 60;

struct Setting {
  std::string name;
  int degree;
  std::vector<double> phi;
  std::vector<std::string> overrides;  // --set KEY=VALUE
};

// The certified header of a setting (what `codegen --method zubov` writes by default).
EvaluatorSpec certified_spec(const GflModel& model, const Setting& s) {
  ZubovLyapunovOptions o;
  o.degree = s.degree;
  o.phi = s.phi;
  const ZubovLyapunov build = build_zubov_lyapunov(gfl_scenario(model), o, "test");
  EvaluatorSpec spec = gfl_evaluator_spec(
      build.zu.V, verified_level(build.level.c, build.level.verified, s.name, build.level.message),
      model.sep_delta());
  certify_evaluator(model, spec);
  return spec;
}

struct Count {
  int accepted = 0, slipped = 0;
  std::string first_slip;
};

Count check_gfl(const Setting& s) {
  Params p;
  for (const auto& o : s.overrides) p.apply_override(o);
  const GflModel model(p);
  const EvaluatorSpec spec = certified_spec(model, s);
  Count n;
  for (int i = 1; i <= kSamples; ++i) {
    const double delta = kDeltaLo + (kDeltaHi - kDeltaLo) * halton(i, 2);
    const double omega = kOmegaLo + (kOmegaHi - kOmegaLo) * halton(i, 3);
    if (!evaluator_is_inside(spec, CodegenPrecision::kDouble, Eigen::Vector2d(delta, omega)))
      continue;
    ++n.accepted;
    // The header wraps δ − δ_s into (−π, π]: the state's own SEP is δ_s + 2πk.
    const int k = static_cast<int>(std::lround((delta - model.sep_delta()) / (2 * kPi)));
    const Outcome fate = test::classify_post_fault(model, {delta, omega});
    if (!(fate.settled && fate.sep_index == k)) {
      if (!n.slipped++)
        n.first_slip =
            "(" + std::to_string(delta) + ", " + std::to_string(omega) + "): " + fate.reason;
    }
  }
  return n;
}

TEST(CertifiedDecision, NoAcceptedStateOfTheBuiltInModelSlips) {
  const std::vector<Setting> settings = {
      {"M = 16", 16, {1, 0, 0.05}, {}},
      {"M = 18", 18, {1, 0, 0.05}, {}},
      {"M = 20", 20, {1, 0, 0.05}, {}},
      {"M = 24", 24, {1, 0, 0.05}, {}},
      {"phi = (1, 0, 0.5)", 16, {1, 0, 0.5}, {}},
      {"Ki = 50", 16, {1, 0, 0.05}, {"Ki=50"}},
      {"Xc = 0.24, M = 12", 12, {1, 0, 0.05}, {"Xc=0.24"}},
      {"Kp = 5, phi = (1, 0, 0.2)", 16, {1, 0, 0.2}, {"Kp=5"}},
  };
  for (const Setting& s : settings) {
    const Count n = check_gfl(s);
    // The region is not empty: with a few hundred accepted states the test says something.
    EXPECT_GT(n.accepted, 50) << s.name;
    EXPECT_EQ(n.slipped, 0) << s.name << ": " << n.slipped << " of " << n.accepted
                            << " accepted states do not settle on their SEP, first "
                            << n.first_slip;
  }
}

// The paper's M = 16 region: the certified one is at most 5 % smaller than the sampled one
// (areas of the star-shaped parts of {V < c} at both levels, on the same rays).
TEST(CertifiedDecision, PaperRegionShrinksByAtMostFivePercent) {
  const GflModel model{Params{}};
  const EvaluatorSpec spec = certified_spec(model, {"M = 16", 16, {1, 0, 0.05}, {}});
  ASSERT_TRUE(spec.certified.has_value());
  const double sampled = sublevel_area(spec.V, spec.level);
  const double certified = sublevel_area(spec.V, spec.certified->level);
  EXPECT_GE(certified, 0.95 * sampled) << certified << " vs " << sampled << " rad^2/s";
  EXPECT_LE(certified, sampled * (1 + 1e-12));
}

// Next to the saddle-node (I_c = 2.25153712 p.u.) the sampled level is absurd (about 2e27, where
// V <= c holds nearly everywhere): no level is certified — the prover finds a counterexample or
// runs out of its budget — so the default decision is "outside" everywhere, and it ends.
TEST(CertifiedDecision, NextToTheSaddleNodeNoLevelIsCertified) {
  Params p;
  p.Ic = 2.25153712;
  const GflModel model(p);
  const ZubovLyapunov z = build_zubov_lyapunov(gfl_scenario(model), ZubovLyapunovOptions{}, "test");
  ASSERT_TRUE(z.level.c);
  EXPECT_GT(*z.level.c, 1e20);
  const CertifyResult r =
      certify(gfl_scenario(model), z.zu.V, *z.level.c, decision_certify_options(2));
  EXPECT_FALSE(r.c_certified) << r.message;
  EXPECT_NE(r.decision, CertifyDecision::kCertified) << r.message;
}

ModelFile model_file(const std::string& name) {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
}

// The model files of up to 3 states (models/): every state the certified header of
// `codegen --model NAME` accepts, among 20 000 states of the default reference box (a tenth of them
// in a box three times as large, a tenth at 100 times), settles on the SEP of its own periods.
TEST(CertifiedDecision, NoAcceptedStateOfAModelFileSlips) {
  for (const std::string name : {"smib", "vanderpol", "gfl", "gfl_pll_lpf"}) {
    const ModelFile model = model_file(name);
    ZubovLyapunovOptions o;
    o.degree = default_certify_degree(model.dimension());
    EvaluatorSpec spec =
        zubov_evaluator_spec(model, build_zubov_lyapunov(model.scenario(), o, "test"), o);
    certify_evaluator(model, spec);
    const FaultScenario& scenario = model.scenario();
    const System& post = scenario.stage(Stage::kPostFault);
    const Eigen::VectorXd& sep = scenario.post_fault_equilibrium();
    const std::vector<double> half = default_half_widths(post, sep);
    const int n = model.dimension();
    Count count;
    for (int i = 1; i <= kSamples; ++i) {
      // Most in the reference box, a tenth at three and a tenth at 100 times its size.
      const double scale = i % 10 == 0 ? 100.0 : i % 10 == 1 ? 3.0 : 1.0;
      Eigen::VectorXd x(n);
      for (int d = 0; d < n; ++d)
        x[d] = sep[d] + scale * half[static_cast<size_t>(d)] * (2 * halton(i, kBases[d]) - 1);
      if (!evaluator_is_inside(spec, CodegenPrecision::kDouble, x)) continue;
      ++count.accepted;
      // A periodic state far out is accepted through the header's wrap: it must settle on the SEP
      // shifted by its own whole periods, however many (up to about 100 in the far ring).
      ClassifyOptions co;
      co.max_revolutions = kMaxRevolutions;
      const Outcome fate = classify(post, sep, x, co);
      bool own = fate.settled;
      for (int d = 0; own && d < n; ++d) {
        const auto& period = post.states()[static_cast<size_t>(d)].period;
        const int k = period ? static_cast<int>(std::lround((x[d] - sep[d]) / *period)) : 0;
        own = fate.shifts.empty() ? k == 0 : fate.shifts[static_cast<size_t>(d)] == k;
      }
      if (!own && !count.slipped++) count.first_slip = fate.reason;
    }
    EXPECT_GT(count.accepted, 50) << name;
    EXPECT_EQ(count.slipped, 0) << name << ": " << count.slipped << " of " << count.accepted
                                << " accepted states do not settle on their SEP, first "
                                << count.first_slip;
  }
}

}  // namespace
}  // namespace lyapkit
