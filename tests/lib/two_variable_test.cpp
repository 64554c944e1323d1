#include "lib/poly/two_variable_internal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "lib/error.h"

namespace lyapkit {
namespace {

// x1^i x2^j evaluated directly, independently of either layout's Horner.
double monomial_sum(const Polynomial2& p, double x1, double x2) {
  double s = 0;
  for (const auto& t : p.terms()) s += t.value * std::pow(x1, t.i) * std::pow(x2, t.j);
  return s;
}

TEST(TwoVariable, ConversionsCopyEveryCoefficientBitForBit) {
  Polynomial2 p(5);
  for (int i = 0; i <= 5; ++i)
    for (int j = 0; i + j <= 5; ++j) p.at(i, j) = (i + 1) * 0.1 - j / 3.0;
  p.at(1, 1) = -0.0;
  const Polynomial n = graded(p);
  ASSERT_EQ(n.dimension(), 2);
  ASSERT_EQ(n.degree(), 5);
  const Polynomial2 back = dense2(n, "test");
  for (int i = 0; i <= 5; ++i)
    for (int j = 0; i + j <= 5; ++j) {
      EXPECT_EQ(n.at({i, j}), p.at(i, j));
      const double a = back.at(i, j), b = p.at(i, j);
      EXPECT_EQ(std::memcmp(&a, &b, sizeof(double)), 0) << i << ' ' << j;
    }
  EXPECT_TRUE(std::signbit(back.at(1, 1)));
  const Eigen::Vector2d x(0.7, -1.3);
  EXPECT_NEAR(n.value(x), monomial_sum(p, x[0], x[1]), 1e-12);
}

TEST(TwoVariable, Dense2NamesItsCallerForAnotherDimension) {
  try {
    dense2(Polynomial(3, 2), "critical level");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("critical level"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lyapkit
