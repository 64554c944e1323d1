// Certified regions of model files (solvers/certify/certify_n.h, issue 11 item 5): the 2-state
// model files' default Zubov regions, the model gfl.toml against the built-in GFL, wrong levels,
// the 3-state filter model, and bad input; checked against independent computations (the model's
// double right-hand side sampled on R, V by its double polynomial).
#include "solvers/certify/certify_n.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <random>

#include "lib/gfl/model.h"
#include "solvers/methods/certify_method.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

constexpr double kAcceptedShare = 0.98;  // issue 11: c_certified ≥ 0.98·c_verified

ModelFile model_file(const std::string& name) {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name + ".toml");
}

// The prover's options of these tests: no CCT estimate; with or without the level search.
CertifyOptions searching() {
  CertifyOptions o;
  o.estimate_cct = false;
  return o;
}
CertifyOptions no_search() {
  CertifyOptions o = searching();
  o.search = false;
  return o;
}

// On a grid over B, every sample of R = {x ∈ B : V ≤ c} away from the SEP has V̇ < 0 with the
// model's double right-hand side (a sampled necessary condition of the proof).
void expect_sampled_decrease(const ModelFile& model, const PolynomialN& V, double c,
                             const CertifyProofN& proof) {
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

// A failing box matters: a "vdot" box's V̇ enclosure reaches 0, a "boundary" box admits V ≤ c.
void expect_named_failures(const CertifyResultN& r) {
  EXPECT_FALSE(r.certified);
  EXPECT_GT(r.proof.failing_count, 0);
  ASSERT_FALSE(r.proof.failing.empty());
  for (const CertifyBoxN& b : r.proof.failing) {
    EXPECT_EQ(b.centre.size(), r.local.n.size());
    if (b.kind == "vdot") {
      EXPECT_GE(b.hi, 0);
    } else {
      EXPECT_EQ(b.kind, "boundary");
      EXPECT_LE(b.lo, r.level);
    }
  }
}

// At `level` (no search) the proof of V fails, with the failing boxes named.
void expect_fails_at(const ModelFile& model, const PolynomialN& V, double c_verified,
                     double level) {
  CertifyOptions o = no_search();
  o.level = level;
  expect_named_failures(certify(model, V, c_verified, o));
}

// The model file gfl.toml is the built-in GFL as data: the same critical level, and the
// built-in's certified level certified again with the model's own tapes. The two level
// searches take different steps (other enclosures of V̇, each jumping to what its own per-cell
// memo proves), so their c_certified agree within the search's tolerance, not to 1e-6.
TEST(CertifyN, GflModelFileAgreesWithTheBuiltInGfl) {
  CertifyOptions o = searching();
  const CertifiedCandidate builtin = certify_zubov(GflModel{Params{}}, ZubovLyapunovOptions{}, o);
  ASSERT_TRUE(builtin.result.c_certified);
  const ModelFile model = model_file("gfl");
  o.search = false;
  o.level = *builtin.result.c_certified;
  const CertifiedCandidateN file = certify_zubov(model, ZubovLyapunovNOptions{}, o);
  EXPECT_NEAR(file.c_verified, builtin.result.c_verified, 1e-6 * builtin.result.c_verified);
  EXPECT_TRUE(file.result.certified) << file.result.proof.message;
  expect_sampled_decrease(model, file.V, *o.level, file.result.proof);
  // The built-in's refuted level holds a point of R with V̇ ≥ 0: the model file fails there too.
  ASSERT_TRUE(builtin.result.c_refuted);
  expect_fails_at(model, file.V, file.c_verified, *builtin.result.c_refuted);
}

TEST(CertifyN, SmibDefaultRegionIsCertified) {
  const ModelFile model = model_file("smib");
  CertifyOptions o = searching();
  const CertifiedCandidateN z = certify_zubov(model, ZubovLyapunovNOptions{}, o);
  const CertifyResultN& r = z.result;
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
TEST(CertifyN, VanderpolCertifiesBelowItsUnboundedDefaultLevel) {
  const ModelFile model = model_file("vanderpol");
  CertifyOptions o = searching();
  const CertifiedCandidateN z = certify_zubov(model, ZubovLyapunovNOptions{}, o);
  const CertifyResultN& r = z.result;
  expect_named_failures(r);
  const CertifyBoxN& b = r.proof.failing.front();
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
TEST(CertifyN, ThreeStateFilterModelIsCertified) {
  const ModelFile model = model_file("gfl_pll_lpf");
  ZubovLyapunovNOptions z;
  z.degree = default_certify_degree(model);
  CertifyOptions o = no_search();
  o.threads = 2;
  const CertifiedCandidateN c = certify_zubov(model, z, o);
  const CertifyResultN& r = c.result;
  EXPECT_TRUE(r.certified) << r.proof.message;
  ASSERT_TRUE(r.c_certified);
  EXPECT_DOUBLE_EQ(*r.c_certified, (1 - CertifyOptions::kDefaultBackoff) * r.c_verified);
  EXPECT_EQ(r.local.n.size(), 3u);
  expect_sampled_decrease(model, c.V, *r.c_certified, r.proof);
  o.level = 2 * *r.c_certified;
  expect_named_failures(certify(model, c.V, r.c_verified, o));
}

TEST(CertifyN, ThreadsDoNotChangeTheCertificate) {
  const ModelFile model = model_file("smib");
  const ZubovLyapunovN build = build_zubov_lyapunov(model, ZubovLyapunovNOptions{}, "test");
  CertifyOptions o = no_search();
  o.level = 2 * *build.level.c;  // a failing level: the failing boxes' order matters too
  o.threads = 1;
  const CertifyResultN one = certify(model, build.zu.V, *build.level.c, o);
  o.threads = 2;
  CertifyResultN two = certify(model, build.zu.V, *build.level.c, o);
  two.seconds = one.seconds;
  EXPECT_EQ(to_json(one), to_json(two));
}

// CertifyOptions::should_stop (issue 22), as for the 2-state prover (certify_test.cpp).
TEST(CertifyN, ShouldStopCancelsAndFalseChangesNothing) {
  const ModelFile model = model_file("smib");
  const ZubovLyapunovN build = build_zubov_lyapunov(model, ZubovLyapunovNOptions{}, "test");
  const CertifyResultN plain = certify(model, build.zu.V, *build.level.c, no_search());
  for (int threads : {1, 2}) {
    CertifyOptions o = no_search();
    o.threads = threads;
    std::atomic<long> polls{0};
    o.should_stop = [&polls] { return ++polls > 100; };
    EXPECT_THROW(certify(model, build.zu.V, *build.level.c, o), Cancelled);
    EXPECT_LE(polls.load(), 100 + threads) << threads;
    polls = 0;
    o.should_stop = [&polls] { return ++polls < 0; };
    CertifyResultN r = certify(model, build.zu.V, *build.level.c, o);
    EXPECT_GE(polls.load(), r.proof.boxes) << threads;
    r.seconds = plain.seconds;
    EXPECT_EQ(to_json(r), to_json(plain)) << threads;
  }
}

TEST(CertifyN, LocalCertificateHoldsOnItsNeighbourhood) {
  const ModelFile model = model_file("smib");
  const ZubovLyapunovN build = build_zubov_lyapunov(model, ZubovLyapunovNOptions{}, "test");
  const CertifyResultN r = certify(model, build.zu.V, *build.level.c, no_search());
  const LocalCertificateN& l = r.local;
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

TEST(CertifyN, RejectsBadInput) {
  const ModelFile model = model_file("smib");
  PolynomialN V(2, 2);
  V.at({2, 0}) = 1;
  V.at({0, 2}) = 0.01;
  CertifyOptions o;
  o.level = 0;
  test::expect_error([&] { certify(model, V, 0.5, o); }, "certify: level must be");
  o.level.reset();
  test::expect_error([&] { certify(model, V, -1, o); }, "certify: c_verified must be");
  PolynomialN W(3, 2);
  test::expect_error([&] { certify(model, W, 0.5, o); }, "certify: V has 3 variables");
  PolynomialN indefinite(2, 2);
  indefinite.at({2, 0}) = 1;
  indefinite.at({0, 2}) = -1;
  test::expect_error([&] { certify(model, indefinite, 0.5, o); }, "not positive definite");
  ZubovLyapunovNOptions z;
  z.degree = 41;
  test::expect_error([&] { certify_zubov(model, z, o); }, "degree must be 2..40");
  test::expect_error([&] { certify_zubov(model_file("smib_one_axis"), {}, o); },
                     "certify: model smib_one_axis has 4 states");
}

}  // namespace
}  // namespace lyapkit
