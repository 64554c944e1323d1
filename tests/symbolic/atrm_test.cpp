// The ATRM coefficient ODE (symbolic/atrm.h) on the built-in GFL (2 states) and the 3-state LPF
// model: the layout, B as the truncated Lie derivative (checked with GiNaC column by column),
// block lower-triangular, the closed form against Eigen's matrix exponential (with resonant
// blocks too), the Lyapunov start, and bad inputs.
#include "symbolic/atrm.h"

#include <ginac/ginac.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "lib/error.h"
#include "lib/gfl/model.h"
#include "symbolic/dynamics.h"
#include "symbolic/model/model_file.h"
#include "tests/taylor_formulas.h"
#include "tests/taylor_gfl.h"

namespace lyapkit {
namespace {

using test::taylor_from_strings;

using test::gfl;

ModelFile lpf() {
  return ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/gfl_pll_lpf.toml");
}

// Real distinct eigenvalues −1, −2: L_2 has −4, −3, −2 and L_3 has −6, ..., −3, so the
// blocks resonate (Jordan chains across degrees) and the closed form needs t·e^{μt} terms.
TaylorSystem resonant(int order) {
  return taylor_from_strings("-x1 + x2^2", "-2*x2 + x1^2", {order});
}

// The closed form against Eigen's matrix exponential: double rounding in both, amplified by
// the non-normality of B (eigenvector conditioning grows with the degree; observed ≤ 4e-12 up
// to N = 30 in the balanced basis).
constexpr double kExpmTolerance = 1e-10;

double relative_error(const Eigen::VectorXd& got, const Eigen::VectorXd& want) {
  return (got - want).norm() / want.norm();
}

// Position in p of x1^i x2^(m−i) (2 states).
int index2(const AtrmLayout& layout, int m, int i) {
  return layout.index(m, layout.order().index(MultiIndex{i, m - i}));
}

TEST(AtrmLayout, CountsCoefficientsOfDegreesTwoToN) {
  EXPECT_EQ(AtrmLayout(2, 2).dimension(), 3);
  const AtrmLayout layout(2, 4);
  EXPECT_EQ(layout.dimension(), 3 + 4 + 5);
  EXPECT_EQ(index2(layout, 3, 0), 3);
  EXPECT_EQ(index2(layout, 4, 4), 11);
  Polynomial V(2, 4);
  V.at({2, 0}) = 1.5;
  V.at({1, 3}) = -2;
  const Polynomial back = layout.unpack(layout.pack(V));
  EXPECT_EQ(back.at({2, 0}), 1.5);
  EXPECT_EQ(back.at({1, 3}), -2);
}

// Independently with GiNaC: [∇V·F_T]_{≤N} for V = x^α, column by column.
void expect_truncated_lie_derivative(const TaylorSystem& system, int N) {
  const int n = system.dimension();
  const AtrmMatrix b = atrm_matrix_exact(system, N);
  const AtrmLayout layout(n, N);
  std::vector<GiNaC::symbol> x;
  for (int s = 0; s < n; ++s) x.emplace_back("x" + std::to_string(s + 1));
  const auto monomial = [&](const MultiIndex& a) {
    GiNaC::ex v = 1;
    for (int s = 0; s < n; ++s) v *= GiNaC::pow(x[s], a[s]);
    return v;
  };
  GiNaC::parser reader;
  std::vector<GiNaC::ex> F(n, 0);
  for (int i = 0; i < n; ++i)
    for (const auto& t : system.exact_terms(i))
      if (total_degree(t.alpha) <= N - 1) F[i] += reader(t.value) * monomial(t.alpha);
  std::vector<std::vector<GiNaC::ex>> dense(layout.dimension(),
                                            std::vector<GiNaC::ex>(layout.dimension(), 0));
  for (const auto& e : b.exact) dense[e.row][e.col] = reader(e.value);
  const MonomialOrder& order = layout.order();
  for (int j = 2; j <= N; ++j)
    for (int l = 0; l < order.size(j); ++l) {
      const GiNaC::ex v = monomial(order.monomial(j, l));
      GiNaC::ex lie = 0;
      for (int i = 0; i < n; ++i) lie += v.diff(x[i]) * F[i];
      lie = lie.expand();
      for (int m = 2; m <= N; ++m)
        for (int k = 0; k < order.size(m); ++k) {
          const MultiIndex& a = order.monomial(m, k);
          GiNaC::ex want = lie;
          for (int s = 0; s < n; ++s) want = want.coeff(x[s], a[s]);
          const GiNaC::ex got = dense[layout.index(m, k)][layout.index(j, l)];
          EXPECT_TRUE((got - want).expand().is_zero())
              << n << " states: row " << m << "," << k << " col " << j << "," << l;
        }
    }
}

TEST(AtrmMatrix, IsTheTruncatedLieDerivativeExactly) {
  expect_truncated_lie_derivative(gfl(5), 6);
  expect_truncated_lie_derivative(lpf().taylor({4}), 5);
}

TEST(AtrmMatrix, IsBlockLowerTriangular) {
  const int N = 8;
  const AtrmMatrix exact = atrm_matrix_exact(gfl(N - 1), N);
  const AtrmLayout layout(2, N);
  for (int m = 2; m <= N; ++m)
    for (int j = m + 1; j <= N; ++j)
      EXPECT_EQ(exact.B.block(index2(layout, m, 0), index2(layout, j, 0), m + 1, j + 1)
                    .cwiseAbs()
                    .maxCoeff(),
                0.0);
}

TEST(AtrmSolution, AgreesWithTheMatrixExponential) {
  for (int N : {4, 8, 12, 22, 30}) {
    const TaylorSystem system = gfl(N - 1);
    const AtrmMatrix b = atrm_matrix_exact(system, N);
    const Eigen::MatrixXd A = system.linear_part();
    const Polynomial V0 = quadratic_lyapunov(A, Eigen::Matrix2d::Identity());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    // Higher terms of natural size: O(0.1) of V0 at |x1| ~ 1, |x2| ~ s (the balancing scale).
    const double s = std::sqrt(std::abs(A(1, 0) / A(0, 1)));
    const AtrmLayout layout(2, N);
    Eigen::VectorXd p0 = layout.pack(V0);
    for (int m = 3; m <= N; ++m)
      for (int i = 0; i <= m; ++i)
        p0[index2(layout, m, i)] = u(rng) * V0.at({2, 0}) / std::pow(s, m - i);
    const AtrmSolution sol(b, A, p0);
    EXPECT_EQ(sol.resonances(), 0);
    for (double t : {0.0, 0.05, 0.2, 0.5}) {
      const Eigen::VectorXd want = (b.B * t).exp() * p0;
      EXPECT_LT(relative_error(sol.coefficients(t), want), kExpmTolerance)
          << "N " << N << " t " << t;
    }
  }
  const ModelFile model = lpf();
  for (int N : {4, 8}) {
    const TaylorSystem system = model.taylor({N - 1});
    const Eigen::MatrixXd A = system.linear_part();
    const AtrmMatrix b = atrm_matrix_exact(system, N);
    const AtrmLayout layout(3, N);
    Eigen::VectorXd p0 = layout.pack(quadratic_lyapunov(A, Eigen::MatrixXd::Identity(3, 3)));
    const AtrmSolution sol(b, A, p0);
    for (double t : {0.0, 0.01, 0.05, 0.2}) {
      const Eigen::VectorXd want = (b.B * t).exp() * p0;
      EXPECT_LT((sol.coefficients(t) - want).norm() / want.norm(), kExpmTolerance)
          << "N " << N << " t " << t;
    }
  }
}

TEST(AtrmSolution, HandlesResonantBlocksWithTimePowers) {
  const int N = 6;
  const TaylorSystem system = resonant(N - 1);
  const AtrmMatrix b = atrm_matrix_exact(system, N);
  const Eigen::MatrixXd A = system.linear_part();
  Eigen::VectorXd p0 = AtrmLayout(2, N).pack(quadratic_lyapunov(A, Eigen::Matrix2d::Identity()));
  const AtrmSolution sol(b, A, p0);
  EXPECT_GT(sol.resonances(), 0);
  for (double t : {0.1, 0.7, 2.0}) {
    const Eigen::VectorXd want = (b.B * t).exp() * p0;
    EXPECT_LT(relative_error(sol.coefficients(t), want), kExpmTolerance) << "t " << t;
  }
}

TEST(QuadraticLyapunov, SolvesTheLyapunovEquation) {
  const Eigen::MatrixXd A = gfl(2).linear_part();
  const Eigen::MatrixXd P =
      quadratic_form(2, quadratic_lyapunov(A, Eigen::Matrix2d::Identity()).part(2));
  EXPECT_LT((A.transpose() * P + P * A + Eigen::Matrix2d::Identity()).norm(), 1e-10);
  EXPECT_GT(P.determinant(), 0);
  EXPECT_THROW(quadratic_lyapunov(-A, Eigen::Matrix2d::Identity()), Error);
  const Eigen::MatrixXd A3 = lpf().taylor({1}).linear_part();
  const Polynomial V3 = quadratic_lyapunov(A3, Eigen::MatrixXd::Identity(3, 3));
  const Eigen::MatrixXd P3 = quadratic_form(3, V3.part(2));
  EXPECT_LT((A3.transpose() * P3 + P3 * A3 + Eigen::MatrixXd::Identity(3, 3)).norm(),
            1e-9 * P3.norm());
}

TEST(Atrm, RejectsBadInputs) {
  EXPECT_THROW(atrm_matrix_exact(gfl(5), 1), Error);
  EXPECT_THROW(atrm_matrix_exact(gfl(5), 31), Error);
  EXPECT_THROW(atrm_matrix_exact(gfl(5), 8), Error);
  const TaylorSystem system = lpf().taylor({5});
  EXPECT_THROW(atrm_matrix_exact(system, 1), Error);
  EXPECT_THROW(atrm_matrix_exact(system, 31), Error);
  EXPECT_THROW(atrm_matrix_exact(system, 8), Error);  // Taylor order 5 < 7
  const AtrmMatrix b = atrm_matrix_exact(system, 4);
  const Eigen::MatrixXd A = system.linear_part();
  const AtrmLayout layout(3, 4);
  const Eigen::VectorXd p0 = Eigen::VectorXd::Ones(layout.dimension());
  EXPECT_THROW(AtrmSolution(b, -A, p0), Error);  // not Hurwitz
  EXPECT_THROW(AtrmSolution(b, A, Eigen::VectorXd::Ones(3)), Error);
  EXPECT_THROW(AtrmSolution(b, A.topLeftCorner(2, 3), p0), Error);
  // Eigenvalues −1, −2, −3: x1x3 and x2² share −4, so L_2 has a repeated eigenvalue.
  AtrmMatrix diagonal;
  diagonal.degree = 2;
  const AtrmLayout two(3, 2);
  diagonal.B = Eigen::MatrixXd::Zero(two.dimension(), two.dimension());
  const Eigen::MatrixXd D = Eigen::Vector3d(-1, -2, -3).asDiagonal();
  for (int k = 0; k < two.order().size(2); ++k) {
    const MultiIndex& a = two.order().monomial(2, k);
    diagonal.B(two.index(2, k), two.index(2, k)) = -(a[0] + 2.0 * a[1] + 3.0 * a[2]);
  }
  EXPECT_THROW(AtrmSolution(diagonal, D, Eigen::VectorXd::Ones(two.dimension())), Error);
}

}  // namespace
}  // namespace lyapkit
