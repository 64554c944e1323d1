// Certified regions (solvers/certify/certify.h, issue 11), for the built-in GFL model (the 2-D
// prover with the analytic ball field) and for model files (the n-state prover on the tapes,
// issue 11 item 5): the acceptance cases, the negative cases and the local certificate; the
// 2-state model files' default Zubov regions, the model gfl.toml against the built-in GFL, the
// 3-state filter model, and bad input. Checked against independent computations (sampling of V̇
// with the model's own double dynamics, the linearisation's Lyapunov equation, V by its double
// polynomial).
#include "solvers/certify/certify.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <random>

#include "lib/gfl/gfl_system.h"
#include "lib/gfl/model.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/certify_method.h"
#include "tests/expect_error.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

// Issue 11 acceptance: the certified level is at least 98% of the sampled (ray) level.
constexpr double kAcceptedShare = 0.98;

// One proof at the default level (no level search, no eCCT).
CertifyOptions fast() {
  CertifyOptions o;
  o.estimate_cct = false;
  o.search = false;
  return o;
}
// No eCCT, with the level search.
CertifyOptions searching() {
  CertifyOptions o;
  o.estimate_cct = false;
  return o;
}

ZubovLyapunovOptions zubov_options(int degree, std::array<double, 3> phi) {
  ZubovLyapunovOptions z;
  z.degree = degree;
  z.phi = {phi.begin(), phi.end()};
  return z;
}

ModelFile model_file(const std::string& name) {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
}

// certify_zubov of a model file, named in its messages.
CertifiedCandidate certify_file(const ModelFile& model, const ZubovLyapunovOptions& z,
                                const CertifyOptions& o) {
  return certify_zubov(model.scenario(), z, o, model.name());
}

// certify() of the built-in model's V.
CertifyResult certify_builtin(const GflModel& model, const Polynomial& V, double c,
                              const CertifyOptions& o) {
  return certify(gfl_scenario(model), V, c, o);
}

// B's grid in 2-D names: cell (i, j) is [x1_min + i h1, ..] × [x2_min + j h2, ..].
struct Grid2 {
  int n1, n2;
  double x1_min, x2_min, h1, h2;
  const std::vector<char>& in;
};
Grid2 grid2(const CellGrid& g) {
  return {g.n[0], g.n[1], g.min[0], g.min[1], g.h[0], g.h[1], g.in};
}

// A failing box must really matter: a "vdot" box has a V̇ enclosure reaching 0; a "boundary"
// box (where B could not be closed) admits V ≤ c.
void expect_named_failures(const CertifyResult& r) {
  EXPECT_FALSE(r.certified);
  EXPECT_GT(r.proof.failing_count, 0);
  ASSERT_FALSE(r.proof.failing.empty());
  for (const CertifyBox& b : r.proof.failing) {
    EXPECT_EQ(b.centre.size(), r.local.n.size());
    if (b.kind == "vdot") {
      EXPECT_GE(b.hi, 0);
      EXPECT_GT(b.width[0] + b.width[1], 0);
    } else {
      EXPECT_EQ(b.kind, "boundary");
      EXPECT_LE(b.lo, r.level);
    }
  }
}

// Every sample of R = {x ∈ B : V ≤ c} on a fine grid has V̇ < 0 with the model's double
// dynamics (an independent, sampled necessary condition of the proof), except at the SEP.
void expect_sampled_decrease(const GflModel& model, const Polynomial& Vn, double c,
                             const CertifyProof& proof) {
  const Polynomial2 V = dense2(Vn, "test");
  const std::array<double, 4> box = {proof.box[0][0], proof.box[0][1], proof.box[1][0],
                                     proof.box[1][1]};
  const VectorField f = post_fault_field(gfl_scenario(model));
  int inside = 0;
  for (int a = 0; a <= 400; ++a)
    for (int b = 0; b <= 400; ++b) {
      const Eigen::Vector2d x(box[0] + (box[1] - box[0]) * a / 400.0,
                              box[2] + (box[3] - box[2]) * b / 400.0);
      if (x.norm() < 1e-6 || !proof.cells.contains(x.data()) || V.value(x[0], x[1]) > c) continue;
      ++inside;
      EXPECT_LT(V.gradient(x[0], x[1]).dot(f(x)), 0) << x.transpose();
    }
  EXPECT_GT(inside, 1000);
}

TEST(Certify, ZubovDegree16IsCertifiedNearItsVerifiedLevel) {
  const GflModel model{Params{}};
  CertifyOptions o;
  const CertifiedCandidate z =
      certify_zubov(gfl_scenario(model), zubov_options(16, {1, 0, 0.05}), o);
  const CertifyResult& r = z.result;
  EXPECT_TRUE(r.certified) << r.proof.message;
  ASSERT_TRUE(r.c_certified);
  EXPECT_GE(*r.c_certified, kAcceptedShare * r.c_verified);
  EXPECT_GT(r.best.boxes, 0);
  EXPECT_EQ(r.best.failing_count, 0);
  // The upward search ends in a bracket of the requested tolerance (or at the cap): its top is
  // the lowest failing level, refuted or not decided.
  const std::optional<double> top = r.c_not_decided ? r.c_not_decided : r.c_refuted;
  if (top) {
    EXPECT_GT(*top, *r.c_certified);
    EXPECT_LE(*top - *r.c_certified, o.tolerance * *top);
  }
  EXPECT_EQ(r.decision, CertifyDecision::kCertified);
  // Failures below c_certified are moot (a higher level is proved): none is reported.
  if (r.c_refuted) EXPECT_GT(*r.c_refuted, *r.c_certified);
  if (r.c_not_decided) EXPECT_GT(*r.c_not_decided, *r.c_certified);
  expect_sampled_decrease(model, z.V, *r.c_certified, r.best);
  // B holds the region: V > c on a sampling of every edge between a cell of B and one outside.
  const Polynomial2 V = dense2(z.V, "test");
  const Grid2 g = grid2(r.best.cells);
  int edges = 0;
  for (int i = 0; i < g.n1; ++i)
    for (int j = 0; j < g.n2; ++j) {
      if (!g.in[static_cast<size_t>(i * g.n2 + j)]) continue;
      const double x1 = g.x1_min + i * g.h1, x2 = g.x2_min + j * g.h2;
      const bool open[4] = {i == 0 || !g.in[static_cast<size_t>((i - 1) * g.n2 + j)],
                            i == g.n1 - 1 || !g.in[static_cast<size_t>((i + 1) * g.n2 + j)],
                            j == 0 || !g.in[static_cast<size_t>(i * g.n2 + j - 1)],
                            j == g.n2 - 1 || !g.in[static_cast<size_t>(i * g.n2 + j + 1)]};
      for (int k = 0; k <= 20; ++k) {
        const double s = k / 20.0;
        if (open[0]) {
          EXPECT_GT(V.value(x1, x2 + s * g.h2), *r.c_certified);
        }
        if (open[1]) {
          EXPECT_GT(V.value(x1 + g.h1, x2 + s * g.h2), *r.c_certified);
        }
        if (open[2]) {
          EXPECT_GT(V.value(x1 + s * g.h1, x2), *r.c_certified);
        }
        if (open[3]) {
          EXPECT_GT(V.value(x1 + s * g.h1, x2 + g.h2), *r.c_certified);
        }
      }
      edges += open[0] + open[1] + open[2] + open[3];
    }
  EXPECT_GT(edges, 4);
  // eCCT at the certified level: conservative against the real CCT (SPEC §4).
  ASSERT_TRUE(r.ecct && r.ecct->ecct && r.ecct->cct);
  EXPECT_LE(*r.ecct->ecct, *r.ecct->cct);
}

TEST(Certify, AtrmSoundDefaultStartIsCertified) {
  const GflModel model{Params{}};
  const CertifiedCandidate a =
      certify_method(gfl_scenario(model), "atrm", {}, AtrmOptions{}, fast());
  EXPECT_TRUE(a.result.certified) << a.result.proof.message;
  ASSERT_TRUE(a.result.c_certified);
  EXPECT_GE(*a.result.c_certified, kAcceptedShare * a.result.c_verified);
  expect_sampled_decrease(model, a.V, *a.result.c_certified, a.result.best);
}

class CertifyGridStrength : public ::testing::TestWithParam<double> {};

TEST_P(CertifyGridStrength, ZubovDegree16IsCertified) {
  const GflModel model = test::model_with_xc(GetParam());
  const CertifiedCandidate z =
      certify_zubov(gfl_scenario(model), zubov_options(16, {1, 0, 0.05}), fast());
  EXPECT_TRUE(z.result.certified) << z.result.proof.message;
  ASSERT_TRUE(z.result.c_certified);
  EXPECT_GE(*z.result.c_certified, kAcceptedShare * z.result.c_verified);
  expect_sampled_decrease(model, z.V, *z.result.c_certified, z.result.best);
}

INSTANTIATE_TEST_SUITE_P(PaperGrids, CertifyGridStrength, ::testing::Values(0.24, 0.6));

TEST(Certify, TwiceTheCertifiedLevelFails) {
  const GflModel model{Params{}};
  const CertifiedCandidate z =
      certify_zubov(gfl_scenario(model), zubov_options(16, {1, 0, 0.05}), fast());
  ASSERT_TRUE(z.result.c_certified);
  CertifyOptions o = fast();
  o.level = 2 * *z.result.c_certified;
  const CertifyResult r = certify_builtin(model, z.V, z.result.c_verified, o);
  expect_named_failures(r);
  EXPECT_FALSE(r.c_certified);
}

// φ = (1, 0, 1) at M = 4 gives a poor region, but a Lyapunov function on it: the proof holds
// 1% below its verified level. Above that level the sublevel set holds the level solver's
// x_star, where V̇ = 0 (SPEC §4), so no proof can hold there.
TEST(Certify, ZubovWithPhi101AtDegree4FailsAboveItsVerifiedLevel) {
  const GflModel model{Params{}};
  const CertifiedCandidate z =
      certify_zubov(gfl_scenario(model), zubov_options(4, {1, 0, 1}), fast());
  EXPECT_TRUE(z.result.certified) << z.result.proof.message;
  CertifyOptions o = fast();
  o.level = 1.01 * z.result.c_verified;
  expect_named_failures(certify_builtin(model, z.V, z.result.c_verified, o));
}

// CertifyOptions::threads: one thread and two give the same proofs, box for box (the threads
// only evaluate boxes ahead of the proof), whether it holds or fails.
void expect_same_proof(const CertifyProof& a, const CertifyProof& b) {
  EXPECT_EQ(a.certified, b.certified);
  EXPECT_EQ(a.cells.in, b.cells.in);
  EXPECT_EQ(a.boxes, b.boxes);
  EXPECT_EQ(a.proved, b.proved);
  EXPECT_EQ(a.discarded, b.discarded);
  EXPECT_EQ(a.local, b.local);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.failing_count, b.failing_count);
  ASSERT_EQ(a.failing.size(), b.failing.size());
  for (size_t k = 0; k < a.failing.size(); ++k) {
    EXPECT_EQ(a.failing[k].centre, b.failing[k].centre);
    EXPECT_EQ(a.failing[k].lo, b.failing[k].lo);
    EXPECT_EQ(a.failing[k].hi, b.failing[k].hi);
  }
}

TEST(Certify, ThreadsDoNotChangeTheProof) {
  const GflModel model{Params{}};
  // M = 16 at its default level (certified), and M = 4, φ = (1, 0, 1) from above its verified
  // level (failing), with the search down to the certified level.
  const CertifiedCandidate z =
      certify_zubov(gfl_scenario(model), zubov_options(16, {1, 0, 0.05}), fast());
  const CertifiedCandidate poor =
      certify_zubov(gfl_scenario(model), zubov_options(4, {1, 0, 1}), fast());
  CertifyOptions searching;
  searching.estimate_cct = false;
  searching.level = 1.01 * poor.result.c_verified;
  for (const auto& [c, o] : {std::pair{&z, fast()}, std::pair{&poor, searching}}) {
    CertifyOptions threads = o;
    threads.threads = 1;
    const CertifyResult one = certify_builtin(model, c->V, c->result.c_verified, threads);
    threads.threads = 2;
    const CertifyResult two = certify_builtin(model, c->V, c->result.c_verified, threads);
    EXPECT_EQ(one.certified, c == &z);
    EXPECT_EQ(one.c_certified, two.c_certified);
    EXPECT_EQ(one.c_refuted, two.c_refuted);
    EXPECT_EQ(one.proofs, two.proofs);
    expect_same_proof(one.proof, two.proof);
    expect_same_proof(one.best, two.best);
  }
}

TEST(Certify, AtrmPaperStartFails) {
  const GflModel model{Params{}};
  AtrmOptions a;
  a.v0 = {1, 0, 0.01};
  a.k0 = 0.8;
  const CertifiedCandidate c = certify_method(gfl_scenario(model), "atrm", {}, a, fast());
  expect_named_failures(c.result);
}

// A counterexample is a point of R: V ≤ c and V̇ ≥ 0 there with the model's double dynamics
// too (an independent evaluation), outside N and in B.
void expect_counterexample(const GflModel& model, const Polynomial& Vn, const CertifyResult& r) {
  const Polynomial2 V = dense2(Vn, "test");
  ASSERT_TRUE(r.c_refuted && r.counterexample);
  const CertifyCounterexample& x = *r.counterexample;
  ASSERT_EQ(x.point.size(), 2u);
  EXPECT_LE(x.level, *r.c_refuted);
  EXPECT_LE(x.v_hi, x.level);
  EXPECT_GE(x.vdot_lo, 0);
  const Eigen::Vector2d p(x.point[0], x.point[1]);
  EXPECT_LE(V.value(p[0], p[1]), x.level);
  EXPECT_GT(V.gradient(p[0], p[1]).dot(post_fault_field(gfl_scenario(model))(p)), 0);
  EXPECT_FALSE(std::abs(p[0]) <= r.local.n[0] && std::abs(p[1]) <= r.local.n[1]);
}

// Above its sampled level (0.8546) the region of V^(16) holds points where V̇ > 0: refuted, with
// the point; the same proof stopped by its box budget is not decided, with no counterexample.
TEST(Certify, RefutedOnlyWithACounterexampleElseNotDecided) {
  const GflModel model{Params{}};
  const CertifiedCandidate z =
      certify_zubov(gfl_scenario(model), zubov_options(16, {1, 0, 0.05}), fast());
  CertifyOptions o = fast();
  o.level = 0.86;
  const CertifyResult refuted = certify_builtin(model, z.V, z.result.c_verified, o);
  EXPECT_EQ(refuted.decision, CertifyDecision::kRefuted);
  EXPECT_FALSE(refuted.c_not_decided);
  EXPECT_EQ(*refuted.c_refuted, 0.86);
  expect_counterexample(model, z.V, refuted);
  EXPECT_EQ(refuted.proof.message.rfind("refuted: V' >= 0 at x = (", 0), 0u)
      << refuted.proof.message;
  EXPECT_TRUE(refuted.proof.cells.contains(refuted.counterexample->point.data()));
  o.level.reset();
  o.max_boxes = 1000;
  const CertifyResult budget = certify_builtin(model, z.V, z.result.c_verified, o);
  EXPECT_EQ(budget.decision, CertifyDecision::kNotDecided);
  EXPECT_FALSE(budget.certified);
  EXPECT_FALSE(budget.c_refuted);
  EXPECT_FALSE(budget.counterexample);
  ASSERT_TRUE(budget.c_not_decided);
  EXPECT_EQ(*budget.c_not_decided, budget.level);
  EXPECT_EQ(budget.proof.message, "not decided: budget of 1000 boxes reached");
  EXPECT_EQ(budget.not_decided, budget.proof.message);
}

// Issue 21: at K_p = 5 ATRM's expansion was not decided in boxes next to the SEP, just outside
// a square N sized by P's largest eigenvalue; N shaped as E = {W ≤ w0} proves it, at 0.99·k0 and
// at k0 itself.
TEST(Certify, AtrmAtKp5IsCertified) {
  Params p;
  p.Kp = 5;
  const GflModel model{p};
  const CertifiedCandidate a =
      certify_method(gfl_scenario(model), "atrm", {}, AtrmOptions{}, fast());
  EXPECT_EQ(a.result.decision, CertifyDecision::kCertified) << a.result.proof.message;
  EXPECT_EQ(a.result.proof.failing_count, 0);
  expect_sampled_decrease(model, a.V, *a.result.c_certified, a.result.best);
  CertifyOptions at_k0 = fast();
  at_k0.level = a.c_verified;
  EXPECT_TRUE(certify_builtin(model, a.V, a.c_verified, at_k0).certified);
}

// N lies in E = {xᵀPx ≤ w0}, and Ẇ < 0 on E \ {0} on a sampling of its boundary.
void expect_local_certificate(const GflModel& model, const LocalCertificate& l) {
  const Eigen::Matrix2d A =
      model.stage(Stage::kPostFault).jacobian(Eigen::Vector2d(model.sep_delta(), 0));
  const Eigen::Matrix2d residual = A.transpose() * l.P + l.P * A + Eigen::Matrix2d::Identity();
  EXPECT_LT(residual.norm(), 1e-9);
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2) {
      const Eigen::Vector2d x(sx * l.n[0], sy * l.n[1]);
      EXPECT_LE(x.dot(l.P * x), l.w0);
    }
  const VectorField f = post_fault_field(gfl_scenario(model));
  for (int k = 0; k < 360; ++k) {
    const double t = 2 * kPi * k / 360;
    Eigen::Vector2d x(std::cos(t), std::sin(t));
    x *= std::sqrt(l.w0 / x.dot(l.P * x));
    EXPECT_LT(2 * x.dot(l.P * f(x)), 0);
  }
}

TEST(Certify, LocalCertificateSolvesTheLyapunovEquation) {
  const GflModel model{Params{}};
  const CertifiedCandidate z =
      certify_zubov(gfl_scenario(model), zubov_options(8, {1, 0, 0.05}), fast());
  expect_local_certificate(model, z.result.local);
  EXPECT_LT(z.result.pm_defect, 1e-10);
  // K_p = 5: P is far from round (P11/P22 ≈ 100); N follows E's shape, longer along x2.
  Params p;
  p.Kp = 5;
  const GflModel stiff{p};
  const CertifyResult r = certify_builtin(stiff, z.V, 0.01, fast());
  expect_local_certificate(stiff, r.local);
  EXPECT_GT(r.local.P(0, 0), 50 * r.local.P(1, 1));
  EXPECT_NEAR(r.local.n[1] / r.local.n[0], std::sqrt(r.local.P(0, 0) / r.local.P(1, 1)), 1e-9);
}

// A level far below the ray search's resolution gives B no extent (issue 22: the flood then
// indexed a grid of zero-width cells and crashed): not decided, with no counterexample.
TEST(Certify, ALevelTooSmallForTheGridIsNotDecided) {
  const GflModel model{Params{}};
  Polynomial2 V(2);
  V.at(2, 0) = 1;
  V.at(0, 2) = 0.01;
  for (double level : {1e-50, 1e-300}) {
    CertifyOptions at = fast();
    at.level = level;
    const CertifyProof p = certify(gfl_scenario(model), graded(V), 1.0, at).proof;
    EXPECT_FALSE(p.certified) << level;
    EXPECT_EQ(p.decision(), CertifyDecision::kNotDecided) << level;
    EXPECT_NE(p.message.find("too small for the grid"), std::string::npos) << p.message;
  }
  // The search down from the least positive double ends too (halving it gives 0, no level).
  CertifyOptions o = fast();
  o.search = true;
  o.level = 5e-324;
  const CertifyResult r = certify_builtin(model, graded(V), 1.0, o);
  EXPECT_FALSE(r.c_certified);
  EXPECT_EQ(r.decision, CertifyDecision::kNotDecided);
}

TEST(Certify, RejectsBadInput) {
  const GflModel model{Params{}};
  Polynomial2 V(2);
  V.at(2, 0) = 1;
  V.at(0, 2) = 0.01;
  CertifyOptions o;
  o.level = -1;
  test::expect_error([&] { certify_builtin(model, graded(V), 0.5, o); }, "certify: level must be");
  o.level.reset();
  test::expect_error([&] { certify_builtin(model, graded(V), 0, o); },
                     "certify: c_verified must be");
  o.tolerance = 0;
  test::expect_error([&] { certify_builtin(model, graded(V), 0.5, o); }, "certify: tolerance");
  o = CertifyOptions{};
  o.max_depth = 100;
  test::expect_error([&] { certify_builtin(model, graded(V), 0.5, o); }, "certify: max_depth");
  test::expect_error(
      [&] {
        certify_zubov(gfl_scenario(model), zubov_options(50, {1, 0, 0.05}), CertifyOptions{});
      },
      "degree must be 2..40");
}

// Model files.

// On a grid over B, every sample of R = {x ∈ B : V ≤ c} away from the SEP has V̇ < 0 with the
// model's double right-hand side (a sampled necessary condition of the proof).
void expect_sampled_decrease(const ModelFile& model, const Polynomial& V, double c,
                             const CertifyProof& proof) {
  const System& post = model.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = model.scenario().post_fault_equilibrium();
  const int n = model.dimension(), steps = n == 2 ? 300 : 40;
  int inside = 0;
  std::vector<int> k(static_cast<size_t>(n), 0);
  while (true) {
    Eigen::VectorXd x(n);
    for (int d = 0; d < n; ++d)
      x[d] = proof.box[d][0] + (proof.box[d][1] - proof.box[d][0]) * k[d] / steps;
    if (x.norm() > 1e-6 && proof.cells.contains(x.data()) && V.value(x) <= c) {
      ++inside;
      EXPECT_LT(V.gradient(x).dot(post.rhs(Eigen::VectorXd(x + sep))), 0) << x.transpose();
    }
    int d = 0;
    while (d < n && ++k[d] > steps) k[d++] = 0;
    if (d == n) break;
  }
  EXPECT_GT(inside, 500);
  // And at random points of B's bounding box (a fixed seed).
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int drawn = 0;
  for (int k = 0; k < 200000; ++k) {
    Eigen::VectorXd x(n);
    for (int d = 0; d < n; ++d)
      x[d] = proof.box[d][0] + (proof.box[d][1] - proof.box[d][0]) * unit(random);
    if (x.norm() < 1e-6 || !proof.cells.contains(x.data()) || !(V.value(x) <= c)) continue;
    ++drawn;
    EXPECT_LT(V.gradient(x).dot(post.rhs(Eigen::VectorXd(x + sep))), 0) << x.transpose();
  }
  EXPECT_GT(drawn, 500);
}

// At `level` (no search) the proof of V fails, with the failing boxes named.
void expect_fails_at(const ModelFile& model, const Polynomial& V, double c_verified, double level) {
  CertifyOptions o = fast();
  o.level = level;
  expect_named_failures(certify(model.scenario(), V, c_verified, o));
}

// The model file gfl.toml is the built-in GFL as data: the same critical level, and the
// built-in's certified level certified again with the model's own tapes. The two level
// searches take different steps (other enclosures of V̇, each jumping to what its own per-cell
// memo proves), so their c_certified agree within the search's tolerance, not to 1e-6.
TEST(CertifyModelFile, GflModelFileAgreesWithTheBuiltInGfl) {
  CertifyOptions o = searching();
  const CertifiedCandidate builtin =
      certify_zubov(gfl_scenario(GflModel{Params{}}), ZubovLyapunovOptions{}, o);
  ASSERT_TRUE(builtin.result.c_certified);
  const ModelFile model = model_file("gfl");
  o.search = false;
  o.level = *builtin.result.c_certified;
  const CertifiedCandidate file = certify_file(model, ZubovLyapunovOptions{}, o);
  EXPECT_NEAR(file.c_verified, builtin.result.c_verified, 1e-6 * builtin.result.c_verified);
  EXPECT_TRUE(file.result.certified) << file.result.proof.message;
  expect_sampled_decrease(model, file.V, *o.level, file.result.proof);
  // The built-in's refuted level holds a point of R with V̇ ≥ 0: the model file fails there too.
  ASSERT_TRUE(builtin.result.c_refuted);
  expect_fails_at(model, file.V, file.c_verified, *builtin.result.c_refuted);
}

TEST(CertifyModelFile, SmibDefaultRegionIsCertified) {
  const ModelFile model = model_file("smib");
  CertifyOptions o = searching();
  const CertifiedCandidate z = certify_file(model, ZubovLyapunovOptions{}, o);
  const CertifyResult& r = z.result;
  EXPECT_TRUE(r.certified) << r.proof.message;
  ASSERT_TRUE(r.c_certified);
  EXPECT_GE(*r.c_certified, kAcceptedShare * r.c_verified);
  if (r.c_refuted) {
    EXPECT_GT(*r.c_refuted, *r.c_certified);
    EXPECT_LE(*r.c_refuted - *r.c_certified, o.tolerance * *r.c_refuted);
  }
  expect_sampled_decrease(model, z.V, *r.c_certified, r.best);
  // Twice the certified level fails, with the failing boxes named.
  expect_fails_at(model, z.V, r.c_verified, 2 * *r.c_certified);
}

// Van der Pol's V^(16) dips far below c outside its star-shaped region, and at 0.99·c_verified
// the set {V ≤ c} reached from the SEP runs into that: no B. The failing box is a real point
// with V < c (checked with V's double polynomial), far outside the star-shaped region; the
// level search then certifies a lower level.
TEST(CertifyModelFile, VanderpolCertifiesBelowItsUnboundedDefaultLevel) {
  const ModelFile model = model_file("vanderpol");
  CertifyOptions o = searching();
  const CertifiedCandidate z = certify_file(model, ZubovLyapunovOptions{}, o);
  const CertifyResult& r = z.result;
  expect_named_failures(r);
  const CertifyBox& b = r.proof.failing.front();
  EXPECT_EQ(b.kind, "boundary");
  const Eigen::Vector2d centre(b.centre[0], b.centre[1]);
  EXPECT_LT(z.V.value(centre), r.level);
  EXPECT_GT(centre.norm(), 3.0);  // the limit cycle, the region's bound, has |x| < 3
  ASSERT_TRUE(r.c_certified);
  EXPECT_LT(*r.c_certified, r.level);
  EXPECT_GT(*r.c_certified, 0.5 * r.c_verified);
  expect_sampled_decrease(model, z.V, *r.c_certified, r.best);
}

// The 3-state model (a stiff low-pass filter, 1/T_f = 100 1/s) at its certify degree: the
// proof holds at 0.99·c_verified, checked on a grid and at random points of R with the model's
// double right-hand side; twice that level fails with its boxes named.
TEST(CertifyModelFile, ThreeStateFilterModelIsCertified) {
  const ModelFile model = model_file("gfl_pll_lpf");
  ZubovLyapunovOptions z;
  z.degree = default_certify_degree(model.dimension());
  CertifyOptions o = fast();
  o.threads = 2;
  const CertifiedCandidate c = certify_file(model, z, o);
  const CertifyResult& r = c.result;
  EXPECT_TRUE(r.certified) << r.proof.message;
  ASSERT_TRUE(r.c_certified);
  EXPECT_DOUBLE_EQ(*r.c_certified, (1 - CertifyOptions::kDefaultBackoff) * r.c_verified);
  EXPECT_EQ(r.local.n.size(), 3u);
  expect_sampled_decrease(model, c.V, *r.c_certified, r.proof);
  o.level = 2 * *r.c_certified;
  expect_named_failures(certify(model.scenario(), c.V, r.c_verified, o));
}

// A model that certifies, for the suites over {built-in GFL, smib, vanderpol}: its scenario and
// Zubov's V with its sampled level (the built-in: M = 8; a model file: the default options).
class CertifyModels : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    ZubovLyapunovOptions z;
    if (GetParam() == "builtin") {
      builtin_.emplace(gfl_scenario(GflModel{Params{}}));
      z = zubov_options(8, {1, 0, 0.05});
    } else {
      file_.emplace(model_file(GetParam()));
    }
    build_.emplace(build_zubov_lyapunov(scenario(), z, "test"));
  }
  const FaultScenario& scenario() const { return file_ ? file_->scenario() : *builtin_; }
  const Polynomial& V() const { return build_->zu.V; }
  double level() const { return *build_->level.c; }

 private:
  std::optional<ModelFile> file_;
  std::optional<FaultScenario> builtin_;
  std::optional<ZubovLyapunov> build_;
};

// CertifyOptions::should_stop (issue 22): polled while the proofs run, on each of their threads;
// once it says true, certify() throws Cancelled and polls no more (the answer is latched); one
// that says false throughout polls at least once a box and changes nothing.
TEST_P(CertifyModels, ShouldStopCancelsAndFalseChangesNothing) {
  const CertifyResult plain = certify(scenario(), V(), level(), fast());
  for (int threads : {1, 2}) {
    CertifyOptions o = fast();
    o.threads = threads;
    std::atomic<long> polls{0};
    o.should_stop = [&polls] { return ++polls > 100; };
    EXPECT_THROW(certify(scenario(), V(), level(), o), Cancelled);
    EXPECT_LE(polls.load(), 100 + threads) << threads;
    polls = 0;
    o.should_stop = [&polls] { return ++polls < 0; };
    CertifyResult r = certify(scenario(), V(), level(), o);
    EXPECT_GE(polls.load(), r.proof.boxes) << threads;
    r.seconds = plain.seconds;
    EXPECT_EQ(to_json(r), to_json(plain)) << threads;
  }
}

TEST_P(CertifyModels, ThreadsDoNotChangeTheCertificate) {
  CertifyOptions o = fast();
  o.level = 2 * level();  // a failing level: the failing boxes' order matters too
  o.threads = 1;
  const CertifyResult one = certify(scenario(), V(), level(), o);
  o.threads = 2;
  CertifyResult two = certify(scenario(), V(), level(), o);
  two.seconds = one.seconds;
  EXPECT_EQ(to_json(one), to_json(two));
}

INSTANTIATE_TEST_SUITE_P(Models, CertifyModels, ::testing::Values("builtin", "smib", "vanderpol"));

TEST(CertifyModelFile, LocalCertificateHoldsOnItsNeighbourhood) {
  const ModelFile model = model_file("smib");
  const ZubovLyapunov build =
      build_zubov_lyapunov(model.scenario(), ZubovLyapunovOptions{}, "test");
  const CertifyResult r = certify(model.scenario(), build.zu.V, *build.level.c, fast());
  const LocalCertificate& l = r.local;
  const System& post = model.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = model.scenario().post_fault_equilibrium();
  // N's corners lie in E = {xᵀPx ≤ w0}; Ẇ < 0 on a sampling of E's boundary.
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2) {
      const Eigen::Vector2d x(sx * l.n[0], sy * l.n[1]);
      EXPECT_LE(x.dot(l.P * x), l.w0 * (1 + 1e-12));
    }
  for (int k = 0; k < 360; ++k) {
    const double t = 2 * kPi * k / 360;
    Eigen::Vector2d x(std::cos(t), std::sin(t));
    x *= std::sqrt(l.w0 / x.dot(l.P * x));
    const Eigen::VectorXd f = post.rhs(Eigen::VectorXd(x + sep)) - post.rhs(sep);
    EXPECT_LT(2 * x.dot(l.P * f), 0);
  }
  EXPECT_LT(r.pm_defect, 1e-12);
}

TEST(CertifyModelFile, RejectsBadInput) {
  const ModelFile model = model_file("smib");
  Polynomial V(2, 2);
  V.at({2, 0}) = 1;
  V.at({0, 2}) = 0.01;
  CertifyOptions o;
  o.level = 0;
  test::expect_error([&] { certify(model.scenario(), V, 0.5, o); }, "certify: level must be");
  o.level.reset();
  test::expect_error([&] { certify(model.scenario(), V, -1, o); }, "certify: c_verified must be");
  Polynomial W(3, 2);
  test::expect_error([&] { certify(model.scenario(), W, 0.5, o); }, "certify: V has 3 variables");
  Polynomial indefinite(2, 2);
  indefinite.at({2, 0}) = 1;
  indefinite.at({0, 2}) = -1;
  test::expect_error([&] { certify(model.scenario(), indefinite, 0.5, o); },
                     "not positive definite");
  ZubovLyapunovOptions z;
  z.degree = 41;
  test::expect_error([&] { certify_file(model, z, o); }, "degree must be 2..40");
  test::expect_error([&] { certify_file(model_file("smib_one_axis"), {}, o); },
                     "certify: model smib_one_axis has 4 states");
}

}  // namespace
}  // namespace lyapkit
