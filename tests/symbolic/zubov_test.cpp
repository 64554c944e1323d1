#include "symbolic/zubov.h"

#include <ginac/ginac.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/model.h"
#include "symbolic/dynamics.h"
#include "symbolic/model/model_file.h"
#include "tests/expect_error.h"
#include "tests/taylor_formulas.h"

namespace lyapkit {
namespace {

using test::taylor_from_strings;

// The built-in GFL's post-fault dynamics about its SEP (the closed form), of the given order.
TaylorSystem gfl(int order) {
  const StageModel stage = make_stage(Params{}, Stage::kPostFault);
  return taylor_gfl(stage, *stage.sep_delta(), {order});
}

// dx1/dt = f1, dx2/dt = f2 (formulas in x1, x2) about the origin.
TaylorSystem formulas(const char* f1, const char* f2, int order) {
  return taylor_from_strings(f1, f2, {order});
}

// Reversed van der Pol (μ = 1): stable origin, the limit cycle bounds its domain.
TaylorSystem van_der_pol(int order) { return formulas("-x2", "x1 + (x1^2 - 1)*x2", order); }

// SMIB swing equation dx2/dt = Pm − Pmax sin(x1 + δs) − d x2, Pm = 0.8, Pmax = 2, d = 0.3.
TaylorSystem smib(int order) {
  return formulas("x2", "0.8 - 2*sin(x1 + asin(2/5)) - 0.3*x2", order);
}

// Builds Σ value·x1^i x2^j from exact terms, independently of lyapkit's own arithmetic.
class Exact {
 public:
  GiNaC::ex polynomial(const std::vector<RationalTerm>& terms) {
    GiNaC::ex sum = 0;
    for (const auto& t : terms)
      sum += number(t.value) * GiNaC::pow(x1, t.alpha[0]) * GiNaC::pow(x2, t.alpha[1]);
    return sum;
  }
  GiNaC::ex number(const std::string& text) {
    GiNaC::parser reader;
    return reader(text);
  }
  GiNaC::symbol x1{"x1"}, x2{"x2"};
};

// The residual ∇V·F_T + φ(1 − V) (form kV) or ∇W·F_T + φ (form kW), F_T = system's Taylor
// polynomial, expanded exactly; returns the terms of degree ≤ degree that do not vanish and
// checks that the construction is not vacuous (some higher term survives).
std::vector<std::string> low_degree_residual(const TaylorSystem& system, const ZubovResult& r,
                                             const GiNaC::ex& phi, int degree, ZubovForm form,
                                             Exact& exact) {
  const GiNaC::ex v = exact.polynomial(r.exact_terms);
  const GiNaC::ex f1 = exact.polynomial(system.exact_terms(0));
  const GiNaC::ex f2 = exact.polynomial(system.exact_terms(1));
  GiNaC::ex residual = v.diff(exact.x1) * f1 + v.diff(exact.x2) * f2 + phi;
  if (form == ZubovForm::kV) residual -= phi * v;
  residual = residual.expand();
  std::vector<std::string> nonzero;
  for (int d = 0; d <= degree; ++d)
    for (int i = 0; i <= d; ++i) {
      const GiNaC::ex c = residual.coeff(exact.x1, i).coeff(exact.x2, d - i);
      if (!c.is_zero())
        nonzero.push_back("x1^" + std::to_string(i) + " x2^" + std::to_string(d - i));
    }
  EXPECT_FALSE(residual.is_zero()) << "residual vanishes identically: the check is vacuous";
  return nonzero;
}

// The cases' φ, exact: q = (1, 0, 0.05) (0.05 rationalises to 1/20 within kRationalTolerance),
// q = (1, 0, 1), and van der Pol's q = (1, 0.5, 2) with phi_higher 0.25 x1³ − 1.5 x1 x2³.
GiNaC::ex gfl_phi(const GiNaC::symbol& x1, const GiNaC::symbol& x2) {
  return x1 * x1 + x2 * x2 / 20;
}
GiNaC::ex unit_phi(const GiNaC::symbol& x1, const GiNaC::symbol& x2) { return x1 * x1 + x2 * x2; }
GiNaC::ex vdp_phi(const GiNaC::symbol& x1, const GiNaC::symbol& x2) {
  return x1 * x1 + x1 * x2 / 2 + 2 * x2 * x2 + GiNaC::pow(x1, 3) / 4 -
         GiNaC::numeric(3, 2) * x1 * GiNaC::pow(x2, 3);
}

// The exact residual of V^(M) for a system, φ (given as options and as the exact `phi`) and
// each of `forms`: no term up to degree M.
struct ResidualCase {
  const char* name;
  TaylorSystem (*system)(int order);  // called with order M − 1
  int degree;
  std::vector<double> q;
  std::vector<Polynomial::Term> phi_higher;
  std::vector<ZubovForm> forms;
  GiNaC::ex (*phi)(const GiNaC::symbol& x1, const GiNaC::symbol& x2);
};
void PrintTo(const ResidualCase& c, std::ostream* os) { *os << c.name; }

class ExactResidualTest : public testing::TestWithParam<ResidualCase> {};

TEST_P(ExactResidualTest, HasNoTermUpToTheDegree) {
  const ResidualCase& c = GetParam();
  const TaylorSystem system = c.system(c.degree - 1);
  ZubovOptions options;
  options.degree = c.degree;
  options.q = c.q;
  options.phi_higher = c.phi_higher;
  Exact exact;
  const GiNaC::ex phi = c.phi(exact.x1, exact.x2);
  for (const ZubovForm form : c.forms) {
    options.form = form;
    const ZubovResult r = zubov(system, options);
    ASSERT_EQ(r.status, ZubovStatus::kOk);
    EXPECT_EQ(low_degree_residual(system, r, phi, c.degree, form, exact),
              std::vector<std::string>{})
        << (form == ZubovForm::kV ? "V-form" : "W-form");
  }
}

INSTANTIATE_TEST_SUITE_P(
    Zubov, ExactResidualTest,
    testing::Values(ResidualCase{"Gfl16", gfl, 16, {1.0, 0.0, 0.05}, {}, {ZubovForm::kV}, gfl_phi},
                    ResidualCase{"VanDerPolWithHigherPhiTerms",
                                 van_der_pol,
                                 12,
                                 {1.0, 0.5, 2.0},
                                 {{{3, 0}, 0.25}, {{1, 3}, -1.5}},
                                 {ZubovForm::kV, ZubovForm::kW},
                                 vdp_phi},
                    ResidualCase{
                        "SmibWForm", smib, 10, {1.0, 0.0, 1.0}, {}, {ZubovForm::kW}, unit_phi}),
    [](const testing::TestParamInfo<ResidualCase>& info) { return std::string(info.param.name); });

TEST(Zubov, ExactSolverPivotsPastZeroDiagonal) {
  // a22 = 0 makes the first diagonal entry of every L_m zero: the exact elimination must swap.
  constexpr int kDegree = 8;
  const TaylorSystem system = formulas("-x1 + x2 + x1*x2", "-x1 - x1^3", kDegree);
  ZubovOptions options;
  options.degree = kDegree;
  options.q = {1.0, 0.0, 1.0};
  const ZubovResult r = zubov(system, options);
  Exact exact;
  const GiNaC::ex phi = unit_phi(exact.x1, exact.x2);
  EXPECT_EQ(low_degree_residual(system, r, phi, kDegree, ZubovForm::kV, exact),
            std::vector<std::string>{});
}

// V^(M)'s exact terms by GiNaC alone, independently of the recursion and its fraction-free solve:
// degree by degree, the m + 1 unknown coefficients of V_m from GiNaC's lsolve of the degree-m
// terms of ∇V^(m)·F_T + φ(1 − V^(m)) (form kW: + φ) = 0, F_T and φ truncated to what they reach.
std::vector<RationalTerm> ginac_zubov(const TaylorSystem& system, const GiNaC::ex& phi, int degree,
                                      ZubovForm form, Exact& exact) {
  const GiNaC::symbol &x1 = exact.x1, &x2 = exact.x2;
  const auto up_to = [](std::vector<RationalTerm> terms, int d) {
    terms.erase(std::remove_if(terms.begin(), terms.end(),
                               [d](const RationalTerm& t) { return total_degree(t.alpha) > d; }),
                terms.end());
    return terms;
  };
  GiNaC::ex v = 0;
  std::vector<RationalTerm> out;
  for (int m = 2; m <= degree; ++m) {
    GiNaC::lst unknowns, equations;
    GiNaC::ex v_m = 0;
    for (int i = 0; i <= m; ++i) {
      const GiNaC::symbol c("c" + std::to_string(i));
      unknowns.append(c);
      v_m += c * GiNaC::pow(x1, i) * GiNaC::pow(x2, m - i);
    }
    const GiNaC::ex w = v + v_m;
    const GiNaC::ex f1 = exact.polynomial(up_to(system.exact_terms(0), m - 1));
    const GiNaC::ex f2 = exact.polynomial(up_to(system.exact_terms(1), m - 1));
    GiNaC::ex residual = w.diff(x1) * f1 + w.diff(x2) * f2 + phi;
    if (form == ZubovForm::kV) residual -= phi * w;
    residual = residual.expand();
    for (int i = 0; i <= m; ++i) equations.append(residual.coeff(x1, i).coeff(x2, m - i) == 0);
    const GiNaC::ex solution = GiNaC::lsolve(equations, unknowns);
    v += v_m.subs(solution);
    for (int i = m; i >= 0; --i) {
      const GiNaC::ex c = unknowns.op(i).subs(solution);
      std::ostringstream text;
      text << c;
      if (!c.is_zero()) out.push_back({{i, m - i}, text.str()});
    }
  }
  return out;
}

// "value*x1^i*x2^j" per term, in order.
std::vector<std::string> texts(const std::vector<RationalTerm>& terms) {
  std::vector<std::string> out;
  for (const auto& t : terms)
    out.push_back(t.value + "*x1^" + std::to_string(t.alpha[0]) + "*x2^" +
                  std::to_string(t.alpha[1]));
  return out;
}

TEST(Zubov, ExactCoefficientsEqualGinacLinearSolves) {
  // Canonical rationals (lowest terms, positive denominator) are unique, so the fraction-free
  // recursion must print exactly GiNaC's numbers: same terms, same text.
  Exact exact;
  const GiNaC::symbol &x1 = exact.x1, &x2 = exact.x2;
  const GiNaC::ex phi_gfl = gfl_phi(x1, x2), phi_unit = unit_phi(x1, x2), phi_vdp = vdp_phi(x1, x2);
  struct Case {
    const char* name;
    TaylorSystem system;
    int degree;
    std::vector<double> q;
    std::vector<Polynomial::Term> phi_higher;
    GiNaC::ex phi;
  };
  const std::vector<Case> cases = {
      {"GFL", gfl(11), 12, {1.0, 0.0, 0.05}, {}, phi_gfl},
      {"van der Pol, higher phi",
       van_der_pol(9),
       10,
       {1.0, 0.5, 2.0},
       {{{3, 0}, 0.25}, {{1, 3}, -1.5}},
       phi_vdp},
      // a22 = 0: every L_m's first pivot is zero, the elimination swaps rows.
      {"zero pivot",
       formulas("-x1 + x2 + x1*x2", "-x1 - x1^3", 9),
       10,
       {1.0, 0.0, 1.0},
       {},
       phi_unit},
      // a11 = 1 > 0 > a22: L_m's diagonal 3i − 2m vanishes inside the band.
      {"zero diagonal",
       formulas("x1 + 2*x2 + x1^2*x2", "-3*x1 - 2*x2 + x2^3", 8),
       9,
       {1.0, 0.0, 1.0},
       {},
       phi_unit},
  };
  for (const Case& c : cases)
    for (const ZubovForm form : {ZubovForm::kV, ZubovForm::kW}) {
      ZubovOptions options;
      options.degree = c.degree;
      options.q = c.q;
      options.phi_higher = c.phi_higher;
      options.form = form;
      const std::vector<RationalTerm> want = ginac_zubov(c.system, c.phi, c.degree, form, exact);
      EXPECT_EQ(texts(zubov(c.system, options).exact_terms), texts(want))
          << c.name << (form == ZubovForm::kV ? ", V-form" : ", W-form");
      EXPECT_GT(want.size(), static_cast<size_t>(c.degree)) << c.name;  // not vacuous
    }
}

// Largest coefficient-wise difference of a and b, each degree relative to the largest |coefficient|
// of that degree in a: a coefficient far below the others of its degree carries the cancellation
// error of its neighbours.
double max_relative_difference(const Polynomial& a, const Polynomial& b) {
  double worst = 0.0;
  for (int d = 2; d <= a.degree(); ++d) {
    double scale = 0.0;
    for (double c : a.part(d)) scale = std::max(scale, std::abs(c));
    for (size_t k = 0; k < a.part(d).size(); ++k)
      worst = std::max(worst, std::abs(a.part(d)[k] - b.part(d)[k]) / scale);
  }
  return worst;
}

TEST(Zubov, DoubleAgreesWithExactAtDegree16) {
  // The double recursion solves the same rationalised problem in floating point; 15 balanced
  // LU solves with rcond ≥ 1e-3 lose a few digits, measured 2e-14. The tolerance leaves
  // margin for other parameters without hiding a wrong index (which gives O(1) differences).
  constexpr double kDoubleVsExactTolerance = 1e-9;
  const TaylorSystem system = gfl(15);
  for (const ZubovForm form : {ZubovForm::kV, ZubovForm::kW}) {
    ZubovOptions options;
    options.degree = 16;
    options.form = form;
    const ZubovResult exact = zubov(system, options);
    options.arithmetic = Arithmetic::kDouble;
    const ZubovResult fp = zubov(system, options);
    EXPECT_EQ(fp.status, ZubovStatus::kOk) << fp.message;
    EXPECT_TRUE(fp.exact_terms.empty());
    EXPECT_LT(max_relative_difference(exact.V, fp.V), kDoubleVsExactTolerance);
  }
}

TEST(Zubov, DegreeTwoSolvesTheLyapunovEquation) {
  // V_2 = xᵀPx with AᵀP + PA = −Q, solved independently through the Kronecker form.
  constexpr double kLinearSolveTolerance = 1e-12;
  for (const TaylorSystem& system : {gfl(1), van_der_pol(1), smib(1)}) {
    ZubovOptions options;
    options.degree = 2;
    options.q = {1.0, 0.4, 0.05};
    options.arithmetic = Arithmetic::kDouble;
    const Polynomial v = zubov(system, options).V;
    const Eigen::Matrix2d a = system.linear_part();
    Eigen::Matrix2d q;
    q << 1.0, 0.2, 0.2, 0.05;
    // vec(AᵀP + PA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P), column-major vec; block (r, c) of the
    // operator is δ_rc Aᵀ + A(c, r) I.
    Eigen::Matrix4d op;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        op.block<2, 2>(2 * r, 2 * c) =
            (r == c ? 1.0 : 0.0) * a.transpose() + a(c, r) * Eigen::Matrix2d::Identity();
    const Eigen::Vector4d p_vec = op.lu().solve(-Eigen::Map<const Eigen::Vector4d>(q.data()));
    const Eigen::Matrix2d p = Eigen::Map<const Eigen::Matrix2d>(p_vec.data());
    const double scale = p.norm();
    EXPECT_NEAR(v.at({2, 0}), p(0, 0), kLinearSolveTolerance * scale);
    EXPECT_NEAR(v.at({1, 1}), 2 * p(0, 1), kLinearSolveTolerance * scale);
    EXPECT_NEAR(v.at({0, 2}), p(1, 1), kLinearSolveTolerance * scale);
    EXPECT_GT(p.determinant(), 0.0);  // V_2 is positive definite
    EXPECT_GT(p(0, 0), 0.0);
  }
}

using test::expect_error;

TEST(Zubov, RejectsBadInputWithClearErrors) {
  const TaylorSystem system = van_der_pol(40);
  const auto run = [&](ZubovOptions options) { return [=, &system] { zubov(system, options); }; };
  ZubovOptions options;
  options.degree = 1;
  expect_error(run(options), "zubov: degree must be 2..40, got 1");
  options.degree = 41;
  expect_error(run(options), "zubov: degree must be 2..40, got 41");
  options.degree = 6;
  options.q = {1.0, 0.0, -1.0};
  expect_error(run(options), "zubov: phi must be positive definite");
  options.q = {1.0, 3.0, 1.0};
  expect_error(run(options), "zubov: phi must be positive definite");
  options.q = {1.0, 0.0, 1.0};
  options.phi_higher = {{{1, 1}, 0.5}};
  expect_error(run(options), "zubov: phi term");
  options.phi_higher = {};
  expect_error([] { zubov(van_der_pol(4), ZubovOptions{}); },
               "zubov: degree 16 needs Taylor order >= 15, the system has 4");
  for (const Arithmetic arithmetic : {Arithmetic::kExact, Arithmetic::kDouble}) {
    ZubovOptions o;
    o.degree = 4;
    o.arithmetic = arithmetic;
    expect_error([&] { zubov(formulas("x2", "x1 - x2", 3), o); },
                 "zubov: linearisation is not Hurwitz (eigenvalues");
    expect_error([&] { zubov(formulas("x2", "-x1", 3), o); },  // a centre
                 "not Hurwitz");
  }
}

// The 2-state system with a third, decoupled state dx3/dt = −x3 and φ + x3²: V's terms free of x3
// are the 2-state V, since ∂V/∂x3·(−x3) vanishes at x3 = 0. So the 3-state sparse elimination
// checks the 2-state tridiagonal kernel, exactly (the rationals are unique) and in double to 1e-12.
TEST(Zubov, TwoStateKernelEqualsTheSparseEliminationOfADecoupledThirdState) {
  // The same balanced L_m, LU-factored in another monomial order.
  constexpr double kDoubleAgreement = 1e-12;
  const std::string path = testing::TempDir() + "/zubov_vdp3.toml";
  {
    std::ofstream file(path);
    file << "name = \"vdp3\"\nstates = [\"x1\", \"x2\", \"x3\"]\n[dynamics]\n"
            "x1 = \"-x2\"\nx2 = \"x1 + (x1^2 - 1)*x2\"\nx3 = \"-x3\"\n";
  }
  const ModelFile three = ModelFile::load(path);
  for (const ZubovForm form : {ZubovForm::kV, ZubovForm::kW}) {
    for (const int degree : {6, 12}) {
      ZubovOptions two;
      two.degree = degree;
      two.form = form;
      two.q = {1.0, 0.0, 0.05};
      ZubovOptions n = two;
      n.q = {1.0, 0.0, 0.0, 0.05, 0.0, 1.0};
      const ZubovResult want = zubov(van_der_pol(degree - 1), two);
      ZubovResult got = zubov(three.taylor({degree - 1}), n);
      auto& terms = got.exact_terms;
      terms.erase(std::remove_if(terms.begin(), terms.end(),
                                 [](const RationalTerm& t) { return t.alpha[2] != 0; }),
                  terms.end());
      ASSERT_EQ(got.exact_terms.size(), want.exact_terms.size());
      for (size_t k = 0; k < got.exact_terms.size(); ++k) {
        EXPECT_EQ(got.exact_terms[k].alpha,
                  (MultiIndex{want.exact_terms[k].alpha[0], want.exact_terms[k].alpha[1], 0}));
        EXPECT_EQ(got.exact_terms[k].value, want.exact_terms[k].value);
      }
      two.arithmetic = Arithmetic::kDouble;
      n.arithmetic = Arithmetic::kDouble;
      const ZubovResult want_d = zubov(van_der_pol(degree - 1), two);
      const ZubovResult got_d = zubov(three.taylor({degree - 1}), n);
      EXPECT_EQ(got_d.status, want_d.status);
      Polynomial got_2(2, degree);
      for (const auto& t : got_d.V.terms())
        if (t.alpha[2] == 0) got_2.at({t.alpha[0], t.alpha[1]}) = t.value;
      EXPECT_LT(max_relative_difference(want_d.V, got_2), kDoubleAgreement) << "degree " << degree;
    }
  }
}

// Σ value·x^alpha from exact terms, independently of lyapkit's arithmetic.
GiNaC::ex polynomial(const std::vector<RationalTerm>& terms, const std::vector<GiNaC::symbol>& x) {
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
TEST(Zubov, ThreeStateResidualHasNoTermOfDegreeAtMostM) {
  constexpr int kDegree = 8;
  const ModelFile file =
      ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/gfl_pll_lpf.toml");
  const TaylorSystem system = file.taylor({kDegree - 1});
  const std::vector<GiNaC::symbol> x = {GiNaC::symbol("x1"), GiNaC::symbol("x2"),
                                        GiNaC::symbol("x3")};
  ZubovOptions options;
  options.degree = kDegree;
  options.q = {1.0, 0.0, 0.0, 0.05, 0.0, 2.0};  // x1² + 0.05 x2² + 2 x3²
  options.phi_higher = {{{0, 1, 2}, 0.5}};      // + 0.5 x2 x3²
  GiNaC::parser reader;
  const GiNaC::ex phi = GiNaC::pow(x[0], 2) + reader("1/20") * GiNaC::pow(x[1], 2) +
                        2 * GiNaC::pow(x[2], 2) + reader("1/2") * x[1] * GiNaC::pow(x[2], 2);
  for (const ZubovForm form : {ZubovForm::kV, ZubovForm::kW}) {
    options.form = form;
    const ZubovResult r = zubov(system, options);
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
    ZubovOptions d = options;
    d.arithmetic = Arithmetic::kDouble;
    constexpr double kDoubleVsExact = 1e-9;  // as the 2-state bound (DoubleAgreesWithExact...)
    EXPECT_LT(max_relative_difference(r.V, zubov(system, d).V), kDoubleVsExact);
  }
}

TEST(Zubov, RejectsInvalidOptions) {
  const TaylorSystem system = gfl(10);
  const auto with = [](auto change) {
    ZubovOptions o;
    o.degree = 8;
    o.q = {1.0, 0.0, 0.05};
    change(o);
    return o;
  };
  const std::vector<ZubovOptions> bad = {
      with([](ZubovOptions& o) { o.degree = 1; }),
      with([](ZubovOptions& o) { o.degree = 41; }),
      with([](ZubovOptions& o) { o.degree = 12; }),  // Taylor order 10 < 11
      with([](ZubovOptions& o) {
        o.q = {1.0, 0.0};
      }),
      with([](ZubovOptions& o) {
        o.q = {1.0, 3.0, 1.0};
      }),  // indefinite
      with([](ZubovOptions& o) {
        o.q = {-1.0, 0.0, -1.0};
      }),
      with([](ZubovOptions& o) {
        o.q = {std::nan(""), 0.0, 1.0};
      }),
      with([](ZubovOptions& o) {
        o.phi_higher = {{{1, 1}, 1.0}};
      }),  // degree 2
      with([](ZubovOptions& o) {
        o.phi_higher = {{{9, 0}, 1.0}};
      }),  // above M
      with([](ZubovOptions& o) {
        o.phi_higher = {{{1, 2, 0}, 1.0}};
      }),
      with([](ZubovOptions& o) {
        o.phi_higher = {{{1, 2}, INFINITY}};
      }),
  };
  for (const auto& o : bad) EXPECT_THROW(zubov(system, o), Error);
  // Forward van der Pol: an unstable origin.
  const TaylorSystem unstable = formulas("x2", "-x1 + (1 - x1^2)*x2", 8);
  EXPECT_THROW(zubov(unstable, with([](ZubovOptions&) {})), Error);
}

}  // namespace
}  // namespace lyapkit
