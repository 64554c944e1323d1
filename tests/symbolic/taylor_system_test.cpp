#include "symbolic/taylor_system.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "symbolic/dynamics.h"
#include "symbolic/model/model_file.h"
#include "symbolic/taylor_system_internal.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

// The GiNaC instantiation of gfl_rhs, expanded by series, against taylor_gfl's closed-form
// derivatives of eq. (3).
TEST(TaylorSystem, TemplateRhsExpansionEqualsTaylorGfl) {
  constexpr int kOrder = 15;
  // Both round P_e sin a, P_e cos a, … to rationals within 1e-15, from slightly different
  // doubles (GiNaC's 17-digit sin against the C library's): a few ulps apart.
  constexpr double kTolerance = 1e-13;
  for (double xc : {0.24, 0.36, 0.6}) {
    const GflModel model = test::model_with_xc(xc);
    for (Stage s : {Stage::kPostFault}) {
      const StageModel& stage = model.stage(s);
      const TaylorSystem closed = taylor_gfl(stage, model.sep_delta(), {kOrder});
      const GiNaC::symbol delta("x1"), omega("x2");
      const auto f = gfl_rhs<GiNaC::ex>(stage, delta, omega);
      const TaylorSystem got =
          taylor_expand({f[0], f[1]}, {delta, omega}, Eigen::Vector2d(model.sep_delta(), 0.0),
                        {kOrder}, "GFL series", "test", "the SEP");
      ASSERT_EQ(got.dimension(), 2);
      ASSERT_EQ(got.order(), kOrder);
      for (int c = 0; c < 2; ++c)
        for (int i = 0; i <= kOrder; ++i)
          for (int j = 0; i + j <= kOrder; ++j) {
            const double a = got.truncated(c).at({i, j}), b = closed.truncated(c).at({i, j});
            EXPECT_NEAR(a, b, kTolerance * std::max(1.0, std::abs(b)))
                << "component " << c << " x1^" << i << " x2^" << j;
          }
    }
  }
}

// Eq. (3) in x1 = δ − δ_s, x2 = ω: dx1/dt = x2 exactly; dx2/dt has the monomials x1^k and
// x1^(k−1) x2 only.
TEST(TaylorSystem, GflClosedFormSitsOnTheMonomialsOfEq3) {
  constexpr int kOrder = 5;
  const StageModel stage = make_stage(Params{}, Stage::kPostFault);
  const TaylorSystem system = taylor_gfl(stage, *stage.sep_delta(), {kOrder});
  const auto f1 = system.exact_terms(0);
  ASSERT_EQ(f1.size(), 1u);
  EXPECT_EQ(f1[0].alpha, (MultiIndex{0, 1}));
  EXPECT_EQ(f1[0].value, "1");
  const auto f2 = system.exact_terms(1);
  ASSERT_EQ(f2.size(), 2u * kOrder);  // P_e, D, sin a, cos a ≠ 0: no coefficient vanishes
  for (int k = 1; k <= kOrder; ++k) {
    EXPECT_EQ(f2[2 * (k - 1)].alpha, (MultiIndex{k, 0}));
    EXPECT_EQ(f2[2 * k - 1].alpha, (MultiIndex{k - 1, 1}));
  }
}

TEST(TaylorSystem, ThreeStateExpansionMatchesDerivativesOfTheFile) {
  const ModelFile file =
      ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/gfl_pll_lpf.toml");
  const TaylorSystem t = file.taylor({6});
  ASSERT_EQ(t.dimension(), 3);
  // The linear part is the Jacobian at the SEP.
  const Eigen::MatrixXd j =
      file.stage(Stage::kPostFault).jacobian(file.scenario().post_fault_equilibrium());
  constexpr double kRational = 1e-14;  // coefficients rationalised to 1e-15 relative
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(t.linear_part()(r, c), j(r, c), kRational * std::max(1.0, std::abs(j(r, c))));
  // The Taylor polynomial approximates F near the SEP to O(|x|^7).
  const Eigen::VectorXd sep = file.scenario().post_fault_equilibrium();
  const Eigen::Vector3d x(0.01, -0.02, 0.005);
  const Eigen::VectorXd f = file.stage(Stage::kPostFault).rhs(Eigen::VectorXd(sep + x));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(t.truncated(i).value(x), f[i], 1e-9 * std::max(1.0, std::abs(f[i])));
}

TEST(TaylorSystem, RejectsANonEquilibriumAndBadOptions) {
  const ModelFile file = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  const auto& s = file.stage(Stage::kPostFault);
  EXPECT_THROW(taylor_about(s, Eigen::Vector2d(0.1, 0.0), {5}), Error);
  EXPECT_THROW(taylor_about(s, Eigen::Vector3d(0.1, 0.0, 0.0), {5}), Error);
  EXPECT_THROW(file.taylor({0}), Error);
  EXPECT_THROW(file.taylor({kMaxTaylorOrder + 1}), Error);
  EXPECT_THROW(file.taylor({5, std::nan("")}), Error);
  const StageModel stage = make_stage(Params{}, Stage::kPostFault);
  EXPECT_THROW(taylor_gfl(stage, 0.1, {5}), Error);
}

}  // namespace
}  // namespace lyapkit
