#include "lib/system.h"

#include <gtest/gtest.h>

#include <Eigen/Core>

namespace lyapkit {
namespace {

Eigen::MatrixXd diagonal(std::initializer_list<double> values) {
  Eigen::VectorXd d(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) d[i++] = v;
  return d.asDiagonal();
}

// The tolerance is kHyperbolicTolerance·max(1, |λ|) per eigenvalue: relative to its own size,
// so a slow mode beside a fast one (a stiff model) is decided, and absolute (in the model's
// time unit) for a slow one.
TEST(System, HyperbolicMeansNoEigenvalueNearTheImaginaryAxis) {
  EXPECT_TRUE(is_hyperbolic(diagonal({-1.0, -2e-4})));
  EXPECT_FALSE(is_hyperbolic(diagonal({-1.0, -5e-5})));
  EXPECT_TRUE(is_hyperbolic(diagonal({-1e5, -5.0})));      // stiff: -5 is far from the axis
  EXPECT_TRUE(is_hyperbolic(diagonal({-1000.0, -0.05})));  // |Re| 0.05 >= 1e-4·max(1, 0.05)
  EXPECT_FALSE(is_hyperbolic(diagonal({-3e-8})));          // x' = -x^3 near 0
  EXPECT_TRUE(is_hyperbolic(diagonal({2.0, -1.0})));       // a saddle is hyperbolic
  Eigen::Matrix2d centre;
  centre << 0, 1, -1, 0;
  EXPECT_FALSE(is_hyperbolic(centre));
  Eigen::Matrix2d light;  // λ = -0.005 ± 100i: |Re| below 1e-4·|λ| = 0.01
  light << -0.005, 100, -100, -0.005;
  EXPECT_FALSE(is_hyperbolic(light));
  light.diagonal().setConstant(-0.02);  // λ = -0.02 ± 100i: above it
  EXPECT_TRUE(is_hyperbolic(light));
  EXPECT_TRUE(is_hurwitz(diagonal({-1.0, -5e-5})));  // Hurwitz, but not hyperbolic enough
  EXPECT_EQ(near_axis_eigenvalues_text(diagonal({-1.0, -5e-5})), "-5e-05+0i");
  EXPECT_FALSE(is_hyperbolic(Eigen::MatrixXd::Constant(1, 1, NAN)));
}

}  // namespace
}  // namespace lyapkit
