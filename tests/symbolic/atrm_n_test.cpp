// The n-state ATRM coefficient ODE (symbolic/atrm_n.h): for n = 2 it reproduces symbolic/atrm on
// the GFL model (B exactly, p(t) to 1e-12) at the default expansions and the paper's start; for
// the 3-state LPF model B is the truncated Lie derivative (checked with GiNaC column by column)
// and the closed form agrees with Eigen's matrix exponential; bad inputs throw.
#include "symbolic/atrm_n.h"

#include <ginac/ginac.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "lib/error.h"
#include "lib/gfl/model.h"
#include "symbolic/atrm.h"
#include "symbolic/dynamics.h"
#include "symbolic/model/model_file.h"

namespace lyapkit {
namespace {

TaylorSystem gfl(int order) {
  const StageModel stage = make_stage(Params{}, Stage::kPostFault);
  return taylor_gfl(stage, *stage.sep_delta(), {order});
}

ModelFile lpf() {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/gfl_pll_lpf.toml");
}

// Largest |a − b| over the coefficients, relative to the largest |coefficient| of a.
double relative_difference(const Polynomial2& a, const PolynomialN& b) {
  double scale = 0.0, worst = 0.0;
  for (const auto& t : a.terms()) scale = std::max(scale, std::abs(t.value));
  for (int m = 0; m <= a.degree(); ++m)
    for (int i = 0; i <= m; ++i) {
      const double got = m <= b.degree() ? b.at({i, m - i}) : 0.0;
      worst = std::max(worst, std::abs(got - a.at(i, m - i)));
    }
  return worst / scale;
}

// The brief's bound for the n = 2 agreement (the same arithmetic in the same order gives 0).
constexpr double kTwoStateAgreement = 1e-12;
// The closed form against Eigen's matrix exponential, as tests/symbolic/atrm_test.cpp.
constexpr double kExpmTolerance = 1e-10;

TEST(AtrmN, TwoStateGflReproducesTheTwoStateAtrm) {
  Polynomial2 paper(2);  // the paper's start δ² + 0.01 ω² (SPEC §4)
  paper.at(2, 0) = 1.0;
  paper.at(0, 2) = 0.01;
  for (int N : {6, 10, 14, 18, 22}) {
    const TaylorSystem system = gfl(N - 1);
    const Eigen::Matrix2d A = system.linear_part();
    const AtrmMatrix two = atrm_matrix_exact(system, N);
    const AtrmMatrix n = atrm_matrix_exact(taylor_n(system), N);
    ASSERT_EQ(two.exact.size(), n.exact.size());
    for (size_t k = 0; k < two.exact.size(); ++k) {  // the same layout and the same rationals
      EXPECT_EQ(two.exact[k].row, n.exact[k].row);
      EXPECT_EQ(two.exact[k].col, n.exact[k].col);
      EXPECT_EQ(two.exact[k].value, n.exact[k].value);
    }
    for (const Polynomial2& V0 : {quadratic_lyapunov(A, Eigen::Matrix2d::Identity()), paper}) {
      const AtrmSolution want(two, A, atrm_pack(V0, N));
      const AtrmLayoutN layout(2, N);
      PolynomialN V0n(2, 2);
      for (int i = 0; i <= 2; ++i) V0n.at({i, 2 - i}) = V0.at(i, 2 - i);
      const AtrmSolutionN got(n, Eigen::MatrixXd(A), layout.pack(V0n));
      EXPECT_EQ(got.terms(), want.terms());
      for (double t : {0.02, 0.1, 0.3, 0.8})
        EXPECT_LE(relative_difference(want.polynomial(t), got.polynomial(t)), kTwoStateAgreement)
            << "N " << N << " t " << t;
    }
  }
}

TEST(AtrmN, ThreeStateMatrixIsTheTruncatedLieDerivative) {
  constexpr int N = 5;
  const TaylorSystemN system = lpf().taylor({N - 1});
  const AtrmMatrix b = atrm_matrix_exact(system, N);
  const AtrmLayoutN layout(3, N);
  const std::vector<GiNaC::symbol> x = {GiNaC::symbol("x1"), GiNaC::symbol("x2"),
                                        GiNaC::symbol("x3")};
  GiNaC::parser reader;
  std::vector<GiNaC::ex> F(3, 0);
  for (int i = 0; i < 3; ++i)
    for (const auto& t : system.exact_terms(i)) {
      GiNaC::ex term = reader(t.value);
      for (int s = 0; s < 3; ++s) term *= GiNaC::pow(x[s], t.alpha[s]);
      F[i] += term;
    }
  std::vector<std::vector<GiNaC::ex>> dense(layout.dimension(),
                                            std::vector<GiNaC::ex>(layout.dimension(), 0));
  for (const auto& e : b.exact) dense[e.row][e.col] = reader(e.value);
  const MonomialOrder& order = layout.order();
  const auto monomial = [&](const MultiIndex& a) {
    GiNaC::ex v = 1;
    for (int s = 0; s < 3; ++s) v *= GiNaC::pow(x[s], a[s]);
    return v;
  };
  for (int j = 2; j <= N; ++j)
    for (int l = 0; l < order.size(j); ++l) {
      const GiNaC::ex v = monomial(order.monomial(j, l));
      GiNaC::ex lie = 0;
      for (int i = 0; i < 3; ++i) lie += v.diff(x[i]) * F[i];
      lie = lie.expand();
      for (int m = 2; m <= N; ++m)
        for (int k = 0; k < order.size(m); ++k) {
          const MultiIndex& a = order.monomial(m, k);
          const GiNaC::ex want = lie.coeff(x[0], a[0]).coeff(x[1], a[1]).coeff(x[2], a[2]);
          const GiNaC::ex got = dense[layout.index(m, k)][layout.index(j, l)];
          EXPECT_TRUE((got - want).expand().is_zero())
              << "row " << m << "," << k << " col " << j << "," << l;
        }
    }
}

TEST(AtrmN, ThreeStateClosedFormAgreesWithTheMatrixExponential) {
  const ModelFile model = lpf();
  for (int N : {4, 8}) {
    const TaylorSystemN system = model.taylor({N - 1});
    const Eigen::MatrixXd A = system.linear_part();
    const AtrmMatrix b = atrm_matrix_exact(system, N);
    const AtrmLayoutN layout(3, N);
    Eigen::VectorXd p0 = layout.pack(quadratic_lyapunov_n(A, Eigen::MatrixXd::Identity(3, 3)));
    const AtrmSolutionN sol(b, A, p0);
    for (double t : {0.0, 0.01, 0.05, 0.2}) {
      const Eigen::VectorXd want = (b.B * t).exp() * p0;
      EXPECT_LT((sol.coefficients(t) - want).norm() / want.norm(), kExpmTolerance)
          << "N " << N << " t " << t;
    }
  }
}

TEST(AtrmN, QuadraticLyapunovSolvesTheLyapunovEquation) {
  const Eigen::MatrixXd A = lpf().taylor({1}).linear_part();
  const PolynomialN V = quadratic_lyapunov_n(A, Eigen::MatrixXd::Identity(3, 3));
  const Eigen::MatrixXd P = quadratic_form(3, V.part(2));
  EXPECT_LT((A.transpose() * P + P * A + Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-9 * P.norm());
}

TEST(AtrmN, RejectsBadInputs) {
  const TaylorSystemN system = lpf().taylor({5});
  EXPECT_THROW(atrm_matrix_exact(system, 1), Error);
  EXPECT_THROW(atrm_matrix_exact(system, 31), Error);
  EXPECT_THROW(atrm_matrix_exact(system, 8), Error);  // Taylor order 5 < 7
  const AtrmMatrix b = atrm_matrix_exact(system, 4);
  const Eigen::MatrixXd A = system.linear_part();
  const AtrmLayoutN layout(3, 4);
  const Eigen::VectorXd p0 = Eigen::VectorXd::Ones(layout.dimension());
  EXPECT_THROW(AtrmSolutionN(b, -A, p0), Error);  // not Hurwitz
  EXPECT_THROW(AtrmSolutionN(b, A, Eigen::VectorXd::Ones(3)), Error);
  EXPECT_THROW(AtrmSolutionN(b, A.topLeftCorner(2, 3), p0), Error);
  // Eigenvalues −1, −2, −3: x1x3 and x2² share −4, so L_2 has a repeated eigenvalue.
  AtrmMatrix diagonal;
  diagonal.degree = 2;
  const AtrmLayoutN two(3, 2);
  diagonal.B = Eigen::MatrixXd::Zero(two.dimension(), two.dimension());
  const Eigen::MatrixXd D = Eigen::Vector3d(-1, -2, -3).asDiagonal();
  for (int k = 0; k < two.order().size(2); ++k) {
    const MultiIndex& a = two.order().monomial(2, k);
    diagonal.B(two.index(2, k), two.index(2, k)) = -(a[0] + 2.0 * a[1] + 3.0 * a[2]);
  }
  EXPECT_THROW(AtrmSolutionN(diagonal, D, Eigen::VectorXd::Ones(two.dimension())), Error);
}

}  // namespace
}  // namespace lyapkit
