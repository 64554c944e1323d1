#include "lib/gfl/gfl_system.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lib/error.h"
#include "lib/units.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

// A deterministic grid of states over two periods of δ and a wide ω range.
std::vector<Eigen::Vector2d> sample_states() {
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 20; ++j) out.emplace_back(-2 * kPi + i * kPi / 10, -60.0 + 6.0 * j);
  return out;
}

TEST(GflSystem, TemplateRhsInDoubleEqualsStageModelBitForBit) {
  for (double xc : {0.24, 0.36, 0.6}) {
    const GflModel model = test::model_with_xc(xc);
    for (Stage s : {Stage::kPreFault, Stage::kFault, Stage::kPostFault}) {
      const GflSystem system(model.params(), model.stage(s), stage_name(s));
      for (const auto& x : sample_states()) {
        const Eigen::Vector2d want = model.stage(s).rhs(x);
        const Eigen::VectorXd got = system.rhs(Eigen::VectorXd(x));
        EXPECT_EQ(got[0], want[0]);
        EXPECT_EQ(got[1], want[1]);
        EXPECT_EQ(system.jacobian(x), model.stage(s).jacobian(x));
      }
    }
  }
}

TEST(GflSystem, DescribesStatesParametersAndDerivedValues) {
  const GflModel model{Params{}};
  const GflSystem system(model.params(), model.stage(Stage::kFault), "fault");
  ASSERT_EQ(system.dimension(), 2);
  EXPECT_EQ(system.states()[0].name, "delta");
  EXPECT_DOUBLE_EQ(*system.states()[0].period, 2 * kPi);
  EXPECT_FALSE(system.states()[1].period.has_value());
  EXPECT_EQ(system.value_of("Ki"), 100.0);
  EXPECT_EQ(system.value_of("Pm"), model.stage(Stage::kFault).Pm);
  EXPECT_EQ(system.value_of("theta1"), model.stage(Stage::kFault).theta1);
  EXPECT_THROW(system.value_of("nope"), Error);
  EXPECT_THROW(system.rhs(Eigen::VectorXd(Eigen::Vector3d(1, 2, 3))), Error);
  EXPECT_THROW(system.jacobian(Eigen::VectorXd(Eigen::Vector3d(1, 2, 3))), Error);
  EXPECT_THROW(newton_equilibrium(system, Eigen::VectorXd(Eigen::Vector3d(1, 2, 3))), Error);
  EXPECT_THROW(newton_equilibrium(system, Eigen::Vector2d(1, 0), {0, 1e-12}), Error);
  EXPECT_THROW(newton_equilibrium(system, Eigen::Vector2d(1, 0), {10, std::nan("")}), Error);
  EXPECT_FALSE(newton_equilibrium(system, Eigen::Vector2d(std::nan(""), 0)).has_value());
}

TEST(GflSystem, ScenarioHasTheModelsEquilibriaAndJump) {
  const GflModel model = test::model_with_rf(0.5);
  const FaultScenario scenario = gfl_scenario(model);
  EXPECT_TRUE(scenario.has_fault());
  EXPECT_EQ(scenario.pre_fault_equilibrium()[0], model.sep_delta());
  EXPECT_EQ(scenario.post_fault_equilibrium()[1], 0.0);
  const Eigen::VectorXd start = scenario.fault_start();
  EXPECT_EQ(start[0], model.fault_start()[0]);
  EXPECT_EQ(start[1], model.fault_start()[1]);
  const Eigen::Vector2d x(1.2, 3.0);
  EXPECT_EQ(scenario.jump(x, Stage::kFault, Stage::kPostFault)[1],
            model.jump(1.2, 3.0, Stage::kFault, Stage::kPostFault));
}

TEST(GflSystem, NewtonFindsTheClosedFormSep) {
  const GflModel model{Params{}};
  const GflSystem system(model.params(), model.stage(Stage::kPostFault), "post-fault");
  const auto x = newton_equilibrium(system, Eigen::Vector2d(model.sep_delta() + 0.3, 1.0));
  ASSERT_TRUE(x.has_value());
  constexpr double kNewtonTolerance = 1e-12;  // residual tolerance over P_e ≈ 20
  EXPECT_NEAR((*x)[0], model.sep_delta(), kNewtonTolerance);
  EXPECT_NEAR((*x)[1], 0.0, kNewtonTolerance);
}

}  // namespace
}  // namespace lyapkit
