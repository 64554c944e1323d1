#include "symbolic/zubov_n.h"

#include <ginac/ginac.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lib/error.h"
#include "symbolic/dynamics.h"
#include "symbolic/model/model_file.h"
#include "symbolic/zubov.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

TaylorSystem gfl(int order) {
  const StageModel stage = make_stage(Params{}, Stage::kPostFault);
  return taylor_gfl(stage, *stage.sep_delta(), {order});
}

// Largest difference of a and b, each degree relative to the largest |coefficient| of that
// degree in a (as tests/symbolic/zubov_test.cpp measures double against exact): a coefficient
// far below the others of its degree carries the cancellation error of its neighbours.
double max_relative_difference(const PolynomialN& a, const PolynomialN& b) {
  double worst = 0.0;
  for (int d = 2; d <= a.degree(); ++d) {
    double scale = 0.0;
    for (double c : a.part(d)) scale = std::max(scale, std::abs(c));
    for (size_t k = 0; k < a.part(d).size(); ++k)
      worst = std::max(worst, std::abs(a.part(d)[k] - b.part(d)[k]) / scale);
  }
  return worst;
}

// The n-state recursion on today's 2-state GFL Taylor data reproduces symbolic/zubov exactly
// (the rationals are unique) and in double to 1e-12.
TEST(ZubovN, TwoStateGflReproducesTheTwoStateZubov) {
  // The same balanced L_m, LU-factored in the opposite monomial order.
  constexpr double kDoubleAgreement = 1e-12;
  for (const ZubovForm form : {ZubovForm::kV, ZubovForm::kW}) {
    for (const int degree : {6, 16}) {
      const TaylorSystem system = gfl(degree - 1);
      ZubovOptions two;
      two.degree = degree;
      two.form = form;
      ZubovNOptions n;
      n.degree = degree;
      n.form = form;
      n.q = {two.q[0], two.q[1], two.q[2]};
      const ZubovResult want = zubov(system, two);
      const ZubovNResult got = zubov_n(taylor_n(system), n);
      ASSERT_EQ(got.exact_terms.size(), want.exact_terms.size());
      for (size_t k = 0; k < got.exact_terms.size(); ++k) {
        EXPECT_EQ(got.exact_terms[k].alpha,
                  (MultiIndex{want.exact_terms[k].i, want.exact_terms[k].j}));
        EXPECT_EQ(got.exact_terms[k].value, want.exact_terms[k].value);
      }
      two.arithmetic = Arithmetic::kDouble;
      n.arithmetic = Arithmetic::kDouble;
      const ZubovResult want_d = zubov(system, two);
      const ZubovNResult got_d = zubov_n(taylor_n(system), n);
      EXPECT_EQ(got_d.status, want_d.status);
      PolynomialN want_n(2, degree);
      for (const auto& t : want_d.V.terms()) want_n.at({t.i, t.j}) = t.value;
      EXPECT_LT(max_relative_difference(want_n, got_d.V), kDoubleAgreement) << "degree " << degree;
    }
  }
}

// Σ value·x^alpha from exact terms, independently of lyapkit's arithmetic.
GiNaC::ex polynomial(const std::vector<RationalTermN>& terms, const std::vector<GiNaC::symbol>& x) {
  GiNaC::ex sum = 0;
  GiNaC::parser reader;
  for (const auto& t : terms) {
    GiNaC::ex term = reader(t.value);
    for (size_t j = 0; j < x.size(); ++j) term *= GiNaC::pow(x[j], t.alpha[j]);
    sum += term;
  }
  return sum;
}

// ∇V·F_T + φ(1 − V) (or ∇W·F_T + φ) for the 3-state LPF model, expanded exactly: no term of
// degree ≤ M survives, and some higher term does (the check is not vacuous).
TEST(ZubovN, ThreeStateResidualHasNoTermOfDegreeAtMostM) {
  constexpr int kDegree = 8;
  const ModelFile file =
      ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/gfl_pll_lpf.toml");
  const TaylorSystemN system = file.taylor({kDegree - 1});
  const std::vector<GiNaC::symbol> x = {GiNaC::symbol("x1"), GiNaC::symbol("x2"),
                                        GiNaC::symbol("x3")};
  ZubovNOptions options;
  options.degree = kDegree;
  options.q = {1.0, 0.0, 0.0, 0.05, 0.0, 2.0};  // x1² + 0.05 x2² + 2 x3²
  options.phi_higher = {{{0, 1, 2}, 0.5}};      // + 0.5 x2 x3²
  GiNaC::parser reader;
  const GiNaC::ex phi = GiNaC::pow(x[0], 2) + reader("1/20") * GiNaC::pow(x[1], 2) +
                        2 * GiNaC::pow(x[2], 2) + reader("1/2") * x[1] * GiNaC::pow(x[2], 2);
  for (const ZubovForm form : {ZubovForm::kV, ZubovForm::kW}) {
    options.form = form;
    const ZubovNResult r = zubov_n(system, options);
    ASSERT_FALSE(r.exact_terms.empty());
    const GiNaC::ex v = polynomial(r.exact_terms, x);
    GiNaC::ex residual = form == ZubovForm::kV ? phi * (1 - v) : phi;
    for (int i = 0; i < 3; ++i) residual += v.diff(x[i]) * polynomial(system.exact_terms(i), x);
    residual = residual.expand();
    const GiNaC::symbol t("t");
    const GiNaC::ex graded =
        residual.subs(GiNaC::lst{x[0] == t * x[0], x[1] == t * x[1], x[2] == t * x[2]}).expand();
    for (int k = 0; k <= kDegree; ++k) EXPECT_TRUE(graded.coeff(t, k).is_zero()) << "degree " << k;
    EXPECT_FALSE(graded.coeff(t, kDegree + 1).is_zero());
    // The double recursion agrees with the exact one.
    ZubovNOptions d = options;
    d.arithmetic = Arithmetic::kDouble;
    constexpr double kDoubleVsExact = 1e-9;  // as zubov_test's 2-state bound
    EXPECT_LT(max_relative_difference(r.V, zubov_n(system, d).V), kDoubleVsExact);
  }
}

TEST(ZubovN, RejectsInvalidOptions) {
  const TaylorSystemN system = taylor_n(gfl(10));
  const auto with = [](auto change) {
    ZubovNOptions o;
    o.degree = 8;
    o.q = {1.0, 0.0, 0.05};
    change(o);
    return o;
  };
  const std::vector<ZubovNOptions> bad = {
      with([](ZubovNOptions& o) { o.degree = 1; }),
      with([](ZubovNOptions& o) { o.degree = 41; }),
      with([](ZubovNOptions& o) { o.degree = 12; }),  // Taylor order 10 < 11
      with([](ZubovNOptions& o) {
        o.q = {1.0, 0.0};
      }),
      with([](ZubovNOptions& o) {
        o.q = {1.0, 3.0, 1.0};
      }),  // indefinite
      with([](ZubovNOptions& o) {
        o.q = {-1.0, 0.0, -1.0};
      }),
      with([](ZubovNOptions& o) {
        o.q = {std::nan(""), 0.0, 1.0};
      }),
      with([](ZubovNOptions& o) {
        o.phi_higher = {{{1, 1}, 1.0}};
      }),  // degree 2
      with([](ZubovNOptions& o) {
        o.phi_higher = {{{9, 0}, 1.0}};
      }),  // above M
      with([](ZubovNOptions& o) {
        o.phi_higher = {{{1, 2, 0}, 1.0}};
      }),
      with([](ZubovNOptions& o) {
        o.phi_higher = {{{1, 2}, INFINITY}};
      }),
  };
  for (const auto& o : bad) EXPECT_THROW(zubov_n(system, o), Error);
  // Forward van der Pol: an unstable origin.
  const TaylorSystemN unstable = taylor_n(taylor_from_strings("x2", "-x1 + (1 - x1^2)*x2", {8}));
  EXPECT_THROW(zubov_n(unstable, with([](ZubovNOptions&) {})), Error);
}

}  // namespace
}  // namespace lyapkit
