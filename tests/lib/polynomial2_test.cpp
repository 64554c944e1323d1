// Horner evaluation of Polynomial2 against term-by-term sums.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lib/poly/polynomial2_internal.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

TEST(Polynomial2, HornerValueAndGradientMatchTermSums) {
  Polynomial2 v(5);
  for (int d = 0; d <= 5; ++d)
    for (int i = 0; i <= d; ++i) v.at(i, d - i) = 0.1 * (i + 1) - 0.07 * (d - i) + 0.01 * d * d;
  const double x1 = 0.7, x2 = -1.3;
  double value = 0, g1 = 0, g2 = 0;
  for (const auto& t : v.terms()) {
    value += t.value * std::pow(x1, t.i) * std::pow(x2, t.j);
    if (t.i > 0) g1 += t.value * t.i * std::pow(x1, t.i - 1) * std::pow(x2, t.j);
    if (t.j > 0) g2 += t.value * t.j * std::pow(x1, t.i) * std::pow(x2, t.j - 1);
  }
  EXPECT_NEAR(v.value(x1, x2), value, 1e-13);
  EXPECT_NEAR(v.gradient(x1, x2)[0], g1, 1e-13);
  EXPECT_NEAR(v.gradient(x1, x2)[1], g2, 1e-13);
}

// The level search's batch form: the same Horner recursion per radius, so the same bits, for
// every count of radii (whole lanes and a tail).
TEST(RayPolynomial2, BatchValuesAndGradientsEqualTheOneRadiusCalls) {
  Polynomial2 v(16);
  for (int d = 0; d <= 16; ++d)
    for (int i = 0; i <= d; ++i) v.at(i, d - i) = std::sin(1.0 + 3 * i + 7 * d) / (1 + d);
  const RayPolynomial2 ray = v.along(2.1, -0.4);
  for (int n = 1; n <= 19; ++n) {
    std::vector<double> r(n), value(n), g1(n), g2(n);
    for (int k = 0; k < n; ++k) r[k] = 0.05 + 0.061 * k;
    ray.values_and_gradients(n, r.data(), value.data(), g1.data(), g2.data());
    for (int k = 0; k < n; ++k) {
      const auto [want, grad] = ray.value_and_gradient(r[k]);
      EXPECT_EQ(value[k], want) << "n = " << n << ", k = " << k;
      EXPECT_EQ(g1[k], grad[0]) << "n = " << n << ", k = " << k;
      EXPECT_EQ(g2[k], grad[1]) << "n = " << n << ", k = " << k;
    }
  }
}

TEST(Polynomial2, TermsAreOrderedByDegreeAndSkipZeros) {
  Polynomial2 v(2);
  v.at(0, 2) = 3;
  v.at(2, 0) = 1;
  const auto t = v.terms();
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].i, 2);
  EXPECT_EQ(t[1].j, 2);
}

// A term outside the degree, or a bad degree, is an Error for the caller, never an abort.
TEST(Polynomial2, MissingTermsAndBadDegreesAreErrors) {
  Polynomial2 v(3);
  const Polynomial2& cv = v;
  test::expect_error([&] { v.at(2, 2) = 1; }, "no term x1^2 x2^2 in a polynomial of degree 3");
  test::expect_error([&] { (void)cv.at(-1, 0); }, "no term x1^-1 x2^0");
  test::expect_error([] { Polynomial2 p(-1); }, "degree must be in [0, 1000], got -1");
  EXPECT_EQ(cv.at(3, 0), 0.0);
}

}  // namespace
}  // namespace lyapkit
