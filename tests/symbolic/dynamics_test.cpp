#include "symbolic/dynamics.h"

#include <cln/rational.h>
#include <cln/rational_io.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/model.h"
#include "tests/expect_error.h"
#include "tests/taylor_formulas.h"

namespace lyapkit {
namespace {

using test::taylor_from_strings;

StageModel post_fault() { return make_stage(Params{}, Stage::kPostFault); }
double sep() { return *post_fault().sep_delta(); }

// Largest |coefficient| of a homogeneous part.
double scale(const std::vector<double>& part) {
  double s = 0.0;
  for (double c : part) s = std::max(s, std::abs(c));
  return s;
}

TEST(Dynamics, GflPartsSumToTheRhsWithinTheTaylorRemainder) {
  // |F(x) − F_T(x)| = O(|x|^(order+1)): halving x divides the error by about 2^(order+1).
  constexpr int kOrder = 5;
  const TaylorSystem system = taylor_gfl(post_fault(), sep(), {kOrder});
  const auto error = [&](double h) {
    const Eigen::Vector2d x(h, 3.0 * h);
    const Eigen::Vector2d taylor(system.truncated(0).value(x), system.truncated(1).value(x));
    return (post_fault().rhs({x[0] + sep(), x[1]}) - taylor).norm();
  };
  for (double h : {0.1, 0.05}) {
    const double ratio = error(h) / error(h / 2);
    EXPECT_GT(ratio, 0.7 * std::pow(2.0, kOrder + 1)) << "h = " << h;
    EXPECT_LT(ratio, 1.4 * std::pow(2.0, kOrder + 1)) << "h = " << h;
  }
  EXPECT_LT(error(0.01), 1e-9);
}

TEST(Dynamics, GflLinearPartIsTheJacobianAtTheSep) {
  const StageModel stage = post_fault();
  const TaylorSystem system = taylor_gfl(stage, sep(), {2});
  const Eigen::MatrixXd want = stage.jacobian({sep(), 0.0});
  EXPECT_LT((system.linear_part() - want).norm(), 1e-13 * want.norm());
}

TEST(Dynamics, GflAgreesWithTheSameModelWrittenAsFormulas) {
  // The formula path (GiNaC series, floats rationalised after expansion) and the analytic GFL
  // path (constants rationalised, then divided by k!) differ by rounding only.
  constexpr double kRoundingTolerance = 1e-12;
  constexpr int kOrder = 12;
  const StageModel s = post_fault();
  const std::string f2 = fmt::format(
      "{:.17g} - {:.17g}*sin(x1 + {:.17g}) - {:.17g}*cos(x1 + "
      "{:.17g})*x2",
      s.Pm, s.Pe, sep() - s.theta1, s.D, sep() - s.theta1);
  const TaylorSystem formulas = taylor_from_strings("x2", f2, {kOrder});
  const TaylorSystem gfl = taylor_gfl(s, sep(), {kOrder});
  for (int n = 0; n < 2; ++n)
    for (int k = 1; k <= kOrder; ++k) {
      const std::vector<double>&want = gfl.truncated(n).part(k),
            &got = formulas.truncated(n).part(k);
      const double tolerance = kRoundingTolerance * std::max(scale(want), 1e-300);
      for (int i = 0; i <= k; ++i)  // graded index k − i: x1^i x2^(k − i)
        EXPECT_NEAR(got[k - i], want[k - i], tolerance)
            << "component " << n << ", x1^" << i << " x2^" << k - i;
    }
}

TEST(Dynamics, GflExactCoefficientsAreShortRationalsCloseToTheDoubles) {
  const StageModel s = post_fault();
  const TaylorSystem system = taylor_gfl(s, sep(), {4});
  const double a = sep() - s.theta1;
  // Linear part of dx2/dt: −P_e cos a x1 − D cos a x2.
  const auto terms = system.exact_terms(1);
  ASSERT_GE(terms.size(), 2u);
  ASSERT_EQ(terms[0].alpha[0], 1);
  ASSERT_EQ(terms[1].alpha[1], 1);
  for (const auto& [term, want] :
       {std::pair{terms[0], -s.Pe * std::cos(a)}, std::pair{terms[1], -s.D * std::cos(a)}}) {
    const cln::cl_RA exact(term.value.c_str());
    EXPECT_LE(std::abs(cln::double_approx(exact) - want), 2 * kRationalTolerance * std::abs(want));
    EXPECT_LT(term.value.size(), 25u) << term.value;  // not a 2^-52 binary fraction
  }
}

TEST(Dynamics, FormulasKeepExactNumbersExact) {
  const TaylorSystem vdp = taylor_from_strings("-x2", "x1 + (x1^2 - 1)*x2", {5});
  const auto f1 = vdp.exact_terms(0), f2 = vdp.exact_terms(1);
  ASSERT_EQ(f1.size(), 1u);
  EXPECT_EQ(f1[0].value, "-1");
  ASSERT_EQ(f2.size(), 3u);
  EXPECT_EQ(f2[2].alpha[0], 2);
  EXPECT_EQ(f2[2].alpha[1], 1);
  EXPECT_EQ(f2[2].value, "1");
  const TaylorSystem sine = taylor_from_strings("x2", "sin(x1)/3", {5});
  const auto s2 = sine.exact_terms(1);
  ASSERT_EQ(s2.size(), 3u);
  EXPECT_EQ(s2[0].value, "1/3");
  EXPECT_EQ(s2[1].value, "-1/18");
  EXPECT_EQ(s2[2].value, "1/360");
}

using test::expect_error;

TEST(Dynamics, RejectsBadFormulasAndOptions) {
  const auto strings = [](const char* f1, const char* f2, int order = 4) {
    return [=] { taylor_from_strings(f1, f2, {order}); };
  };
  expect_error(strings("x2", "x1 +* 2"), "cannot parse f2");
  expect_error(strings("y", "x1"), "cannot parse f1");
  expect_error(strings("x2", "1 + x1"), "origin is not an equilibrium");
  expect_error(strings("x2", "0.5 + x1"), "origin is not an equilibrium");
  expect_error(strings("x2", "1/x1"), "f2 is singular at the origin");
  expect_error(strings("x2", "sqrt(x1)"), "f2 has no Taylor series");
  expect_error(strings("x2", "I*x1"), "not a real number");
  expect_error(strings("x2", "-x1", 0), "Taylor order must be 1..60, got 0");
  expect_error(strings("x2", "-x1", 61), "Taylor order must be 1..60, got 61");
  expect_error([] { taylor_gfl(post_fault(), sep() + 0.1, {4}); }, "is not an equilibrium");
  expect_error([] { taylor_gfl(post_fault(), sep(), {4, -1.0}); }, "rational_tolerance");
}

}  // namespace
}  // namespace lyapkit
