#include "symbolic/atrm.h"

#include <ginac/ginac.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "lib/error.h"
#include "lib/gfl/model.h"
#include "symbolic/dynamics.h"
#include "tests/taylor_gfl.h"

namespace lyapkit {
namespace {

using test::gfl;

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

TEST(AtrmIndex, CountsCoefficientsOfDegreesTwoToN) {
  EXPECT_EQ(atrm_dimension(2), 3);
  EXPECT_EQ(atrm_dimension(4), 3 + 4 + 5);
  EXPECT_EQ(atrm_index(3, 0), 3);
  EXPECT_EQ(atrm_index(4, 4), 11);
  Polynomial2 V(4);
  V.at(2, 0) = 1.5;
  V.at(1, 3) = -2;
  const Polynomial2 back = atrm_unpack(atrm_pack(V, 4), 4);
  EXPECT_EQ(back.at(2, 0), 1.5);
  EXPECT_EQ(back.at(1, 3), -2);
}

TEST(AtrmMatrix, IsTheTruncatedLieDerivativeExactly) {
  // Independently with GiNaC: [∇V·F_T]_{≤N} for V = x^α, column by column.
  const int N = 6;
  const TaylorSystem system = gfl(N - 1);
  const AtrmMatrix b = atrm_matrix_exact(system, N);
  const GiNaC::symbol x1("x1"), x2("x2");
  GiNaC::ex F[2];
  for (int n = 0; n < 2; ++n) {
    F[n] = 0;
    for (const auto& t : system.exact_terms(n))
      if (t.i + t.j <= N - 1)
        F[n] += GiNaC::numeric(t.value.c_str()) * GiNaC::pow(x1, t.i) * GiNaC::pow(x2, t.j);
  }
  std::vector<std::vector<GiNaC::numeric>> dense(atrm_dimension(N),
                                                 std::vector<GiNaC::numeric>(atrm_dimension(N), 0));
  for (const auto& e : b.exact) dense[e.row][e.col] = GiNaC::numeric(e.value.c_str());
  for (int j = 2; j <= N; ++j)
    for (int l = 0; l <= j; ++l) {
      const GiNaC::ex v = GiNaC::pow(x1, l) * GiNaC::pow(x2, j - l);
      const GiNaC::ex lie = (v.diff(x1) * F[0] + v.diff(x2) * F[1]).expand();
      for (int m = 2; m <= N; ++m)
        for (int i = 0; i <= m; ++i) {
          const GiNaC::ex want = lie.coeff(x1, i).coeff(x2, m - i);
          const GiNaC::ex got = dense[atrm_index(m, i)][atrm_index(j, l)];
          EXPECT_TRUE((got - want).expand().is_zero())
              << "row " << m << "," << i << " col " << j << "," << l;
        }
    }
}

TEST(AtrmMatrix, IsBlockLowerTriangularAndDoubleMatchesExact) {
  const int N = 8;
  const TaylorSystem system = gfl(N - 1);
  const AtrmMatrix exact = atrm_matrix_exact(system, N), dbl = atrm_matrix_double(system, N);
  EXPECT_LE((exact.B - dbl.B).cwiseAbs().maxCoeff(), 1e-12 * exact.B.cwiseAbs().maxCoeff());
  for (int m = 2; m <= N; ++m)
    for (int j = m + 1; j <= N; ++j)
      EXPECT_EQ(
          exact.B.block(atrm_index(m, 0), atrm_index(j, 0), m + 1, j + 1).cwiseAbs().maxCoeff(),
          0.0);
}

TEST(AtrmMatrix, RejectsBadDegreeAndShortTaylorOrder) {
  EXPECT_THROW(atrm_matrix_exact(gfl(5), 1), Error);
  EXPECT_THROW(atrm_matrix_exact(gfl(5), 31), Error);
  EXPECT_THROW(atrm_matrix_double(gfl(5), 8), Error);
}

TEST(AtrmSolution, AgreesWithTheMatrixExponential) {
  for (int N : {4, 8, 12, 22, 30}) {
    const TaylorSystem system = gfl(N - 1);
    const AtrmMatrix b = atrm_matrix_exact(system, N);
    const Polynomial2 V0 = quadratic_lyapunov(system.linear_part(), Eigen::Matrix2d::Identity());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    // Higher terms of natural size: O(0.1) of V0 at |x1| ~ 1, |x2| ~ s (the balancing scale).
    const Eigen::Matrix2d A = system.linear_part();
    const double s = std::sqrt(std::abs(A(1, 0) / A(0, 1)));
    Eigen::VectorXd p0 = atrm_pack(V0, N);
    for (int m = 3; m <= N; ++m)
      for (int i = 0; i <= m; ++i) p0[atrm_index(m, i)] = u(rng) * V0.at(2, 0) / std::pow(s, m - i);
    const AtrmSolution sol(b, system.linear_part(), p0);
    EXPECT_EQ(sol.resonances(), 0);
    for (double t : {0.0, 0.05, 0.2, 0.5}) {
      const Eigen::VectorXd want = (b.B * t).exp() * p0;
      EXPECT_LT(relative_error(sol.coefficients(t), want), kExpmTolerance)
          << "N " << N << " t " << t;
    }
  }
}

TEST(AtrmSolution, HandlesResonantBlocksWithTimePowers) {
  const int N = 6;
  const TaylorSystem system = resonant(N - 1);
  const AtrmMatrix b = atrm_matrix_exact(system, N);
  Eigen::VectorXd p0 =
      atrm_pack(quadratic_lyapunov(system.linear_part(), Eigen::Matrix2d::Identity()), N);
  const AtrmSolution sol(b, system.linear_part(), p0);
  EXPECT_GT(sol.resonances(), 0);
  for (double t : {0.1, 0.7, 2.0}) {
    const Eigen::VectorXd want = (b.B * t).exp() * p0;
    EXPECT_LT(relative_error(sol.coefficients(t), want), kExpmTolerance) << "t " << t;
  }
}

TEST(QuadraticLyapunov, SolvesTheLyapunovEquation) {
  const Eigen::Matrix2d A = gfl(2).linear_part();
  const Polynomial2 V = quadratic_lyapunov(A, Eigen::Matrix2d::Identity());
  Eigen::Matrix2d P;
  P << V.at(2, 0), V.at(1, 1) / 2, V.at(1, 1) / 2, V.at(0, 2);
  EXPECT_LT((A.transpose() * P + P * A + Eigen::Matrix2d::Identity()).norm(), 1e-10);
  EXPECT_GT(P.determinant(), 0);
  EXPECT_THROW(quadratic_lyapunov(-A, Eigen::Matrix2d::Identity()), Error);
}

}  // namespace
}  // namespace lyapkit
