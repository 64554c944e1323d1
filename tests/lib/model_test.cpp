// The model of SPEC §1 against an independent complex-arithmetic computation.
#include "lib/gfl/model.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <complex>

#include "lib/error.h"
#include "lib/gfl/params.h"
#include "lib/units.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

constexpr double kExact = 1e-12;  // same formulas in double: agreement to rounding

struct Reference {
  double Zeq1, theta1, Zeq2, theta2, Pm, Pe, D;
};

// SPEC §1 written out directly from the paper's eq. (1)-(3), Table VI values.
Reference reference(double Xc, bool fault) {
  using C = std::complex<double>;
  const C Zc(0.0, Xc), Zg(0.0, 0.12), Zl(0.5, 5.0);
  const double Rf = 1.0 / 529.0;
  const C Zl_eff = fault ? 1.0 / (1.0 / Zl + 1.0 / Rf) : Zl;
  const C z1 = Zl_eff / (Zg + Zl_eff);
  const C z2 = Zl_eff * Zg / (Zl_eff + Zg) + Zc;
  const double Ug = 1.1, Ki = 100, Kp = 10, Ic = 1;
  return {std::abs(z1),
          std::arg(z1),
          std::abs(z2),
          std::arg(z2),
          Ki * std::abs(z2) * Ic * std::sin(std::arg(z2)),
          Ki * std::abs(z1) * Ug,
          Kp * std::abs(z1) * Ug};
}

class ModelGridStrength : public ::testing::TestWithParam<double> {};

TEST_P(ModelGridStrength, StagesMatchIndependentComplexArithmetic) {
  Params p;
  p.Xc = GetParam();
  const GflModel model(p);
  for (Stage stage : {Stage::kPreFault, Stage::kFault, Stage::kPostFault}) {
    const Reference r = reference(p.Xc, stage == Stage::kFault);
    const StageModel& s = model.stage(stage);
    EXPECT_NEAR(s.Zeq1, r.Zeq1, kExact);
    EXPECT_NEAR(s.theta1, r.theta1, kExact);
    EXPECT_NEAR(s.Zeq2, r.Zeq2, kExact);
    EXPECT_NEAR(s.theta2, r.theta2, kExact);
    EXPECT_NEAR(s.Pm, r.Pm, 1e-10);
    EXPECT_NEAR(s.Pe, r.Pe, 1e-10);
    EXPECT_NEAR(s.D, r.D, 1e-11);
  }
}

TEST_P(ModelGridStrength, EquilibriaAreZerosOfTheDynamics) {
  Params p;
  p.Xc = GetParam();
  const GflModel model(p);
  const StageModel& s = model.stage(Stage::kPostFault);
  for (double delta : {model.sep_delta(), model.uep_delta(), model.uep_delta() - 2 * kPi}) {
    const Eigen::Vector2d f = s.rhs({delta, 0.0});
    EXPECT_NEAR(f[1], 0.0, 1e-10) << delta;
    EXPECT_NEAR(s.ucq(delta), 0.0, 1e-12);  // U_cq = 0 at equilibrium (dx_I/dt = 0)
  }
  // The SEP is a stable focus/node, the UEP a saddle.
  const Eigen::Matrix2d a = s.jacobian({model.sep_delta(), 0.0});
  EXPECT_LT(a.trace(), 0.0);
  EXPECT_GT(a.determinant(), 0.0);
  EXPECT_LT(s.jacobian({model.uep_delta(), 0.0}).determinant(), 0.0);
}

TEST_P(ModelGridStrength, ScrIsInverseTheveninImpedance) {
  Params p;
  p.Xc = GetParam();
  EXPECT_NEAR(scr(GflModel(p)), 1.0 / reference(p.Xc, false).Zeq2, kExact);
}

INSTANTIATE_TEST_SUITE_P(PaperGrids, ModelGridStrength, ::testing::Values(0.24, 0.36, 0.6));

TEST(Model, ScrDefinitionGivesTheSpecValues) {
  // SPEC §1: 1/|Z_eq2| gives 2.80, 2.10, 1.39 for X_c = 0.24, 0.36, 0.6.
  const double want[] = {2.80, 2.10, 1.39};
  const double xc[] = {0.24, 0.36, 0.6};
  for (int k = 0; k < 3; ++k) {
    Params p;
    p.Xc = xc[k];
    EXPECT_NEAR(scr(GflModel(p)), want[k], 0.005) << "SPEC quotes 2 decimals";
  }
}

TEST(Model, SwitchingJumpIsProportionalGainTimesUcqStep) {
  const GflModel model{Params{}};
  const double delta = 1.3, omega = 2.0;
  const double ucq_fault = model.stage(Stage::kFault).ucq(delta);
  const double ucq_normal = model.stage(Stage::kPreFault).ucq(delta);
  EXPECT_NEAR(model.jump(delta, omega, Stage::kPreFault, Stage::kFault),
              omega + 10.0 * (ucq_fault - ucq_normal), kExact);
  // Inception from the SEP, where U_cq = 0 before the fault.
  EXPECT_NEAR(model.fault_start()[1], 10.0 * model.stage(Stage::kFault).ucq(model.sep_delta()),
              kExact);
  EXPECT_GT(model.fault_start()[1], 0.0);  // the PLL speeds up at inception
}

TEST(Model, ResistanceInOhmsIsConvertedOnTheTableViBase) {
  EXPECT_DOUBLE_EQ(kBaseImpedanceOhm, 529.0);
  EXPECT_DOUBLE_EQ(ohm_to_pu(529.0), 1.0);
}

TEST(Model, RejectsNoEquilibriumNamingTheCause) {
  Params p;
  p.Ic = 5;
  try {
    GflModel model(p);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no equilibrium"), std::string::npos) << e.what();
  }
}

TEST(Params, RejectsInvalidValuesNamingTheParameter) {
  struct Case {
    double Params::*member;
    double value;
    const char* name;
  };
  const Case cases[] = {{&Params::Ki, -1, "Ki"},   {&Params::Kp, 0, "Kp"},
                        {&Params::Ug, 0, "Ug"},    {&Params::Ic, -1, "Ic"},
                        {&Params::Rc, -0.1, "Rc"}, {&Params::Rf_ohm, 0, "Rf_ohm"}};
  for (const Case& c : cases) {
    Params p;
    p.*c.member = c.value;
    try {
      p.validate("model");
      ADD_FAILURE() << c.name << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
  Params zero_grid;
  zero_grid.Xg = 0;
  EXPECT_THROW(zero_grid.validate("model"), Error);
}

TEST(Params, OverridesParseStrictly) {
  Params p;
  p.apply_override("Xc=0.6");
  EXPECT_DOUBLE_EQ(p.Xc, 0.6);
  EXPECT_THROW(p.apply_override("Xc=0.6x"), Error);
  EXPECT_THROW(p.apply_override("Xc=nan"), Error);
  EXPECT_THROW(p.apply_override("Xc"), Error);
  EXPECT_THROW(p.apply_override("Bogus=1"), Error);
}

TEST(Params, EveryParameterHasAPlausibleRangeNamedInTheMessage) {
  for (const ParamInfo& info : param_table()) {
    SCOPED_TRACE(info.key);
    EXPECT_LT(info.min, info.max);
    const Params table_vi;
    EXPECT_GE(table_vi.*info.member, info.min);
    EXPECT_LE(table_vi.*info.member, info.max);
    for (double outside : {info.max * 2 + 1, info.min - 1, std::nan(""), HUGE_VAL}) {
      Params p;
      p.*info.member = outside;
      test::expect_error([&] { p.validate("model"); },
                         std::string("model: ") + info.key + " must be in [");
      test::expect_error([&] { p.validate("model"); }, info.unit);
    }
  }
}

TEST(Params, SubnormalAndHugeGainsAreReadThenRefusedForTheirRange) {
  Params p;
  p.apply_override("Ki=1e-308");  // a number, if a useless one
  test::expect_error([&] { p.validate("model"); },
                     "model: Ki must be in [0.1, 10000] 1/s^2 per p.u. (PLL integral gain), got "
                     "1e-308");
  p.apply_override("Ki=1e308");
  test::expect_error([&] { p.validate("model"); }, "got 1e+308");
}

TEST(Model, ResonantNetworkIsNamedAsSuch) {
  Params p;
  p.Rg = p.Rl = 0;
  p.Xg = -p.Xl;  // Z_g + Z_l = 0
  test::expect_error([&] { GflModel m(p); }, "model: the pre-fault network is resonant");
}

}  // namespace
}  // namespace lyapkit
