#include "lib/poly/polynomial.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lib/error.h"
#include "lib/poly/polynomial2_internal.h"

namespace lyapkit {
namespace {

TEST(MonomialOrder, CountsAndOrdersMonomialsGraded) {
  const MonomialOrder order(3, 4);
  EXPECT_EQ(order.size(0), 1);
  EXPECT_EQ(order.size(2), 6);
  EXPECT_EQ(order.size(4), 15);  // C(6, 4)
  // x1², x1x2, x1x3, x2², x2x3, x3²: the order of φ's coefficients.
  const std::vector<MultiIndex> want = {{2, 0, 0}, {1, 1, 0}, {1, 0, 1},
                                        {0, 2, 0}, {0, 1, 1}, {0, 0, 2}};
  EXPECT_EQ(order.monomials(2), want);
  for (int d = 0; d <= 4; ++d)
    for (int k = 0; k < order.size(d); ++k) EXPECT_EQ(order.index(order.monomial(d, k)), k);
}

TEST(MonomialOrder, RejectsBadSizes) {
  EXPECT_THROW(MonomialOrder(0, 3), Error);
  EXPECT_THROW(MonomialOrder(kMaxStates + 1, 3), Error);
  EXPECT_THROW(MonomialOrder(2, -1), Error);
  EXPECT_THROW(MonomialOrder(2, 61), Error);
}

TEST(Polynomial, AgreesWithPolynomial2ForTwoStates) {
  Polynomial2 p2(5);
  Polynomial pn(2, 5);
  for (int i = 0; i <= 5; ++i)
    for (int j = 0; i + j <= 5; ++j) {
      const double c = std::sin(1.0 + 3 * i + 7 * j);
      p2.at(i, j) = c;
      pn.at({i, j}) = c;
    }
  constexpr double kRoundoff = 1e-13;  // different summation orders, |terms| ~ 1
  for (double x1 : {-0.7, 0.1, 0.9})
    for (double x2 : {-1.1, 0.0, 0.4}) {
      const auto [v, g] = pn.value_and_gradient(Eigen::Vector2d(x1, x2));
      EXPECT_NEAR(v, p2.value(x1, x2), kRoundoff);
      EXPECT_NEAR(g[0], p2.gradient(x1, x2)[0], kRoundoff);
      EXPECT_NEAR(g[1], p2.gradient(x1, x2)[1], kRoundoff);
    }
  const auto t2 = p2.terms();
  const auto tn = pn.terms();
  ASSERT_EQ(t2.size(), tn.size());
  for (size_t k = 0; k < t2.size(); ++k) {
    EXPECT_EQ(tn[k].alpha, (MultiIndex{t2[k].i, t2[k].j}));
    EXPECT_EQ(tn[k].value, t2[k].value);
  }
}

TEST(Polynomial, EvaluatesThreeVariablesAgainstAHandWrittenFormula) {
  Polynomial p(3, 3);
  p.at({0, 0, 0}) = 1.5;
  p.at({1, 0, 2}) = -2.0;  // −2 x1 x3²
  p.at({0, 2, 0}) = 0.5;   // 0.5 x2²
  const Eigen::Vector3d x(0.3, -1.2, 0.7);
  const auto [v, g] = p.value_and_gradient(x);
  EXPECT_DOUBLE_EQ(v, 1.5 - 2 * 0.3 * 0.49 + 0.5 * 1.44);
  EXPECT_DOUBLE_EQ(g[0], -2 * 0.49);
  EXPECT_DOUBLE_EQ(g[1], -1.2);
  EXPECT_DOUBLE_EQ(g[2], -4 * 0.3 * 0.7);
}

TEST(Polynomial, MissingTermIsAnErrorNotAnAbort) {
  Polynomial p(3, 2);
  EXPECT_THROW(p.at({3, 0, 0}), Error);
  EXPECT_THROW(p.at({1, 0}), Error);
  EXPECT_THROW(p.at({-1, 1, 0}), Error);
  EXPECT_THROW(p.value(Eigen::Vector2d(1, 2)), Error);
  EXPECT_THROW(p.along(Eigen::Vector4d(1, 2, 3, 4)), Error);
}

TEST(RayPolynomial, AgreesWithTheFullEvaluation) {
  Polynomial p(3, 4);
  for (int d = 0; d <= 4; ++d)
    for (size_t k = 0; k < p.part(d).size(); ++k) p.part(d)[k] = std::cos(1.0 + d + 3.0 * k);
  const Eigen::Vector3d w(0.3, -0.8, 0.5);
  const RayPolynomial ray = p.along(w);
  constexpr double kRoundoff = 1e-13;  // Horner in r against the monomial sum, |terms| ~ 1
  for (double r : {0.0, 0.4, 1.3}) {
    const auto [v, g] = p.value_and_gradient(r * w);
    const auto [vr, gr] = ray.value_and_gradient(r);
    EXPECT_NEAR(vr, v, kRoundoff);
    EXPECT_NEAR(ray.value(r), v, kRoundoff);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(gr[j], g[j], kRoundoff);
  }
}

}  // namespace
}  // namespace lyapkit
