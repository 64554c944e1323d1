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

// The tolerance is kHyperbolicTolerance·max(1, largest |λ|): relative to the spectral scale,
// and absolute (in the model's time unit) for a slow system.
TEST(System, HyperbolicMeansNoEigenvalueNearTheImaginaryAxis) {
  EXPECT_TRUE(is_hyperbolic(diagonal({-1.0, -2e-4})));
  EXPECT_FALSE(is_hyperbolic(diagonal({-1.0, -5e-5})));
  EXPECT_TRUE(is_hyperbolic(diagonal({-1000.0, -0.2})));
  EXPECT_FALSE(is_hyperbolic(diagonal({-1000.0, -0.05})));  // below 1e-4·1000
  EXPECT_FALSE(is_hyperbolic(diagonal({-3e-8})));           // x' = -x^3 near 0: max(1, ρ) = 1
  EXPECT_TRUE(is_hyperbolic(diagonal({2.0, -1.0})));        // a saddle is hyperbolic
  Eigen::Matrix2d centre;
  centre << 0, 1, -1, 0;
  EXPECT_FALSE(is_hyperbolic(centre));
  EXPECT_TRUE(is_hurwitz(diagonal({-1.0, -5e-5})));  // Hurwitz, but not hyperbolic enough
  EXPECT_DOUBLE_EQ(hyperbolic_threshold(diagonal({-1000.0, -1.0})), kHyperbolicTolerance * 1000);
  EXPECT_DOUBLE_EQ(hyperbolic_threshold(diagonal({-0.5})), kHyperbolicTolerance);
  EXPECT_EQ(near_axis_eigenvalues_text(diagonal({-1.0, -5e-5})), "-5e-05+0i");
  EXPECT_FALSE(is_hyperbolic(Eigen::MatrixXd::Constant(1, 1, NAN)));
}

}  // namespace
}  // namespace lyapkit
