// sincos_batch against std::sin and std::cos (glibc's libm, accurate to < 1 ulp).
#include "lib/sincos_batch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace lyapkit {
namespace {

// The header's promise: within 2 ulp of a value of magnitude ≤ 1.
constexpr double kTwoUlp = 2 * std::numeric_limits<double>::epsilon();

TEST(SincosBatch, AgreesWithStdWithinTwoUlpOverTheReducedRange) {
  // 2·10^5 angles spread over [−1e5, 1e5] and dense in [−50, 50] (the level search's angles),
  // with the quadrant edges ±π/4 + kπ/2 where the reduction switches polynomials.
  std::vector<double> x;
  for (int k = -100000; k < 100000; ++k) x.push_back(k % 2 ? 5e-4 * k + 0.1 : 0.99999 * k);
  for (int k = -40; k <= 40; ++k)
    for (double e : {-1e-15, 0.0, 1e-15}) x.push_back(0.25 * M_PI + k * 0.5 * M_PI + e);
  for (double e : {0.0, -0.0, 1e-300, -1e-300, 1e-9, 1e5, -1e5}) x.push_back(e);
  std::vector<double> s(x.size()), c(x.size());
  sincos_batch(static_cast<int>(x.size()), x.data(), s.data(), c.data());
  double worst = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    worst = std::max({worst, std::abs(s[k] - std::sin(x[k])), std::abs(c[k] - std::cos(x[k]))});
    ASSERT_LE(std::abs(s[k] - std::sin(x[k])), kTwoUlp) << "sin at x = " << x[k];
    ASSERT_LE(std::abs(c[k] - std::cos(x[k])), kTwoUlp) << "cos at x = " << x[k];
  }
  EXPECT_GT(worst, 0.0);  // a real polynomial path, not std::sin in disguise
}

TEST(SincosBatch, AnglesOutsideTheReducedRangeAreExactlyStd) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> x = {1.5e5, -3e7, 1e300, inf, -inf, std::nan("")};
  std::vector<double> s(x.size()), c(x.size());
  sincos_batch(static_cast<int>(x.size()), x.data(), s.data(), c.data());
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(s[k], std::sin(x[k]));
    EXPECT_EQ(c[k], std::cos(x[k]));
  }
  for (size_t k = 3; k < x.size(); ++k) {
    EXPECT_TRUE(std::isnan(s[k]));
    EXPECT_TRUE(std::isnan(c[k]));
  }
}

}  // namespace
}  // namespace lyapkit
