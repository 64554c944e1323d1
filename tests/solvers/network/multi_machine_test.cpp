// The multi-machine study (paper §V.C, SPEC §6) on networks/wscc9.m: equilibrium, the outcomes
// of Fig. 13, the extra-impedance readings, the Thevenin equivalent, and bad input.
#include "solvers/network/multi_machine.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lib/gfl/model.h"
#include "lib/units.h"
#include "solvers/network/case_file.h"
#include "solvers/network/thevenin.h"
#include "solvers/network/thevenin_trigger.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

using test::expect_error;

const PowerCase& wscc9() {
  static const PowerCase pc = read_matpower_case(LYAPKIT_SOURCE_DIR "/networks/wscc9.m");
  return pc;
}

MultiMachineResult run(ResetMode mode, const StudyOptions& so = {}, MultiMachineOptions mo = {}) {
  mo.reset.mode = mode;
  return simulate_multi_machine(prepare_study(wscc9(), so), mo);
}

TEST(MultiMachine, StaysAtTheLoadFlowEquilibriumWithoutADisturbance) {
  // A fault of 1e12 Ω changes nothing: every state must stay where the load flow put it,
  // which checks machines' EMFs, impedance loads and the converter current against it.
  constexpr double kEquilibriumTolerance = 1e-7;  // p.u. and rad/s; RK4 round-off only
  for (bool lvrt : {true, false}) {
    SCOPED_TRACE(lvrt ? "LVRT on" : "LVRT off (constant current)");
    StudyOptions so;
    so.converter.lvrt.enabled = lvrt;
    const NetworkStudy study = prepare_study(wscc9(), so);
    MultiMachineOptions mo;
    mo.fault.rf_ohm = 1e12;
    mo.t_end = 2.0;
    const MultiMachineResult r = simulate_multi_machine(study, mo);
    const double u0 = std::abs(study.load_flow.v[study.converter.node]);
    for (const NetworkTraceRow& row : r.trace) {
      ASSERT_NEAR(row.u, u0, kEquilibriumTolerance) << "t = " << row.t;
      ASSERT_NEAR(row.p, study.converter.s0.real(), kEquilibriumTolerance) << "t = " << row.t;
      ASSERT_NEAR(row.q, study.converter.s0.imag(), kEquilibriumTolerance) << "t = " << row.t;
      ASSERT_NEAR(row.omega, 0.0, kEquilibriumTolerance) << "t = " << row.t;
      ASSERT_NEAR(row.omega_coi, 0.0, kEquilibriumTolerance) << "t = " << row.t;
    }
    EXPECT_TRUE(r.synchronized);
  }
}

TEST(MultiMachine, MachineEmfsMatchAndersonAndFouad) {
  // With the converter delivering exactly G2's published flow and no extra impedance, the
  // operating point is the published one, so the classical machines' E' must be Anderson &
  // Fouad's (Example 2.6): E'1 = 1.0566∠2.2717°, E'3 = 1.0170∠13.1752°.
  constexpr double kEmfTolerance = 2e-4;       // p.u.; published to 4 decimals
  constexpr double kAngleToleranceDeg = 0.01;  // published to 4 decimals of a degree
  const Grid original = make_grid(wscc9());
  StudyOptions so;
  so.extra = ExtraImpedance::kNone;
  so.converter.q_mvar = solve_load_flow(original).generation[original.index(2)].imag() * 100;
  const NetworkStudy s = prepare_study(wscc9(), so);
  ASSERT_EQ(s.machines.size(), 2u);
  const double want_emf[] = {1.0566, 1.0170}, want_deg[] = {2.2717, 13.1752};
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(s.machines[k].emf, want_emf[k], kEmfTolerance);
    EXPECT_NEAR(s.machines[k].delta0 * 180.0 / kPi, want_deg[k], kAngleToleranceDeg);
  }
}

TEST(MultiMachine, ConverterDeliversTableVII) {
  // Table VII: P = 163 MW, Q = 20 Mvar; |I_c| = 0.817 p.u. on 200 MVA, φ_I = 0.123 rad.
  const NetworkStudy s = prepare_study(wscc9(), {});
  EXPECT_NEAR(s.converter.s0.real() * 100, 163.0, 1e-6);
  EXPECT_NEAR(s.converter.s0.imag() * 100, 20.0, 1e-6);
  // |φ_I| = atan(20/163) whatever the voltage; the current lags the voltage (it delivers Q),
  // which is φ_I < 0 in SPEC §1's convention (I_c∠(δ + φ_I)).
  EXPECT_NEAR(s.converter.phi_i, -std::atan(20.0 / 163.0), 1e-9);
  EXPECT_NEAR(std::abs(s.converter.phi_i), 0.123, 0.0015);  // the paper gives 3 digits
  // |I_c| = |S|/|U|: the paper's 0.817 needs |U_2| = 1.005 p.u.; this reading has 0.982.
  const double u2 = std::abs(s.load_flow.v[s.converter.node]);
  EXPECT_NEAR(s.converter.i_c, std::hypot(1.63, 0.2) / u2 / 2.0, 1e-9);
}

TEST(MultiMachine, ReproducesTheOutcomesOfFig13) {
  const MultiMachineResult none = run(ResetMode::kNone);
  const MultiMachineResult omega = run(ResetMode::kOmega);
  const MultiMachineResult both = run(ResetMode::kOmegaDelta);
  EXPECT_FALSE(none.synchronized) << none.outcome;
  EXPECT_TRUE(omega.synchronized) << omega.outcome;
  EXPECT_TRUE(both.synchronized) << both.outcome;
  EXPECT_FALSE(none.reset_time.has_value());
  ASSERT_TRUE(omega.reset_time.has_value());
  EXPECT_NEAR(*omega.reset_time, 0.2 + 0.1 + 0.02, 1e-9);  // 0.02 s after clearing
  // Smaller post-fault voltage and power swings under ω&δ reset.
  EXPECT_LT(both.max_voltage_deviation, omega.max_voltage_deviation);
  EXPECT_LT(both.max_power_deviation, omega.max_power_deviation);
  // "The final δ_c value is close to the pre-fault value."
  constexpr double kCloseRad = 0.2;  // the paper's "close", read from Fig. 13's scale
  EXPECT_NEAR(both.final_delta, both.pre_fault_delta, kCloseRad);
}

TEST(MultiMachine, HalvingTheStepChangesNeitherOutcomeNorSwings) {
  // The fixed RK4 step is converged: the same run at dt/2 agrees.
  constexpr double kStepTolerance = 2e-3;  // p.u.; RK4 at 1e-4 s, current held per step
  MultiMachineOptions fine;
  fine.dt = 5e-5;
  for (ResetMode mode : {ResetMode::kOmega, ResetMode::kOmegaDelta}) {
    SCOPED_TRACE(reset_mode_name(mode));
    const MultiMachineResult a = run(mode), b = run(mode, {}, fine);
    EXPECT_EQ(a.synchronized, b.synchronized);
    EXPECT_NEAR(a.max_voltage_deviation, b.max_voltage_deviation, kStepTolerance);
    EXPECT_NEAR(a.max_power_deviation, b.max_power_deviation, kStepTolerance);
  }
}

TEST(MultiMachine, ReadingsOfTheExtraImpedanceBehaveAsTheIssueReports) {
  StudyOptions so;
  so.extra = ExtraImpedance::kSeries;  // 0.03 + j0.3 on 100 MVA: no operating point
  expect_error([&] { prepare_study(wscc9(), so); }, "load flow did not converge");
  so.extra = ExtraImpedance::kSeriesConverterBase;
  const NetworkStudy s = prepare_study(wscc9(), so);
  EXPECT_NEAR(std::abs(s.load_flow.v[s.converter.node]), 0.98, 0.005);  // |U_2| ≈ 0.98 p.u.
  ASSERT_TRUE(s.extra_node_id.has_value());
  EXPECT_EQ(*s.extra_node_id, 12);  // after the buses (1..9) and internal nodes (10, 11)
  for (ExtraImpedance reading : {ExtraImpedance::kParallel, ExtraImpedance::kNone}) {
    SCOPED_TRACE(extra_impedance_name(reading));
    so.extra = reading;
    EXPECT_TRUE(run(ResetMode::kNone, so).synchronized);  // nothing loses synchronism
  }
}

TEST(MultiMachine, WithoutLvrtOmegaResetLosesSynchronismToo) {
  // The issue's prototype (constant current): ω reset at 0.02 s loses synchronism, ω&δ does not.
  StudyOptions so;
  so.converter.lvrt.enabled = false;
  EXPECT_FALSE(run(ResetMode::kNone, so).synchronized);
  EXPECT_FALSE(run(ResetMode::kOmega, so).synchronized);
  EXPECT_TRUE(run(ResetMode::kOmegaDelta, so).synchronized);
}

TEST(Thevenin, ReproducesTheConverterBusVoltageOfTheLoadFlow) {
  const NetworkStudy s = prepare_study(wscc9(), {});
  std::vector<Complex> emf;
  for (const Machine& m : s.machines) emf.push_back(std::polar(m.emf, m.delta0));
  const TheveninEquivalent th = thevenin_equivalent(s, emf);
  const Complex u = s.load_flow.v[s.converter.node];
  const Complex current = std::conj(s.converter.s0 / u);  // the converter's injection
  EXPECT_NEAR(std::abs(th.u_th + th.z_th * current - u), 0.0, 1e-9);
}

TEST(Thevenin, SingleMachineEquivalentHasTheConverterOperatingPointAsItsSep) {
  // At the operating point U_cq = 0, so eq. (2) of the equivalent must vanish at
  // δ_c0 − angle_offset: the single-machine SEP is the multi-machine PLL angle.
  const NetworkStudy s = prepare_study(wscc9(), {});
  std::vector<Complex> emf;
  for (const Machine& m : s.machines) emf.push_back(std::polar(m.emf, m.delta0));
  const TheveninEquivalent th = thevenin_equivalent(s, emf);
  const SingleMachineEquivalent sm = single_machine_equivalent(th, s);
  const GflModel model(sm.params);
  EXPECT_NEAR(std::remainder(model.sep_delta() + sm.angle_offset - s.converter.delta0, 2 * kPi),
              0.0, 1e-9);
  // And U_cq(δ) of eq. (2) equals the equivalent's q-axis voltage at any angle.
  const Complex i_pll = std::polar(s.converter.i_c * s.converter.scale, s.converter.phi_i);
  for (double delta : {-2.0, 0.3, 1.7, 3.0}) {
    const Complex u = th.u_th + th.z_th * i_pll * std::polar(1.0, delta);
    EXPECT_NEAR(model.stage(Stage::kPostFault).ucq(delta - sm.angle_offset),
                (u * std::polar(1.0, -delta)).imag(), 1e-9);
  }
}

TEST(MultiMachine, LyapunovTriggerResetsOnlyOutsideTheRegion) {
  const StudyOptions so;
  const NetworkStudy s = prepare_study(wscc9(), so);
  MultiMachineOptions mo;
  mo.reset.mode = ResetMode::kOmegaDelta;
  mo.reset.trigger = NetworkTrigger::kLyapunov;
  ZubovLyapunovOptions zubov;
  zubov.degree = 10;  // enough to judge a state far outside (V ≫ c); keeps the test fast
  const MultiMachineResult r = simulate_multi_machine(s, mo, make_thevenin_zubov_rule(s, zubov));
  ASSERT_TRUE(r.decision.has_value());
  EXPECT_TRUE(r.decision->fire) << r.decision->message;
  if (r.decision->level) EXPECT_GT(r.decision->value, *r.decision->level);
  EXPECT_TRUE(r.reset_time.has_value());
  EXPECT_TRUE(r.synchronized) << r.outcome;
  // A negligible fault leaves the state at the SEP: inside, so no reset.
  mo.fault.rf_ohm = 1e12;
  const MultiMachineResult quiet =
      simulate_multi_machine(s, mo, make_thevenin_zubov_rule(s, zubov));
  ASSERT_TRUE(quiet.decision.has_value());
  EXPECT_FALSE(quiet.decision->fire) << quiet.decision->message;
  EXPECT_FALSE(quiet.reset_time.has_value());
}

TEST(MultiMachine, BadBusesAreOneClearError) {
  StudyOptions so;
  so.converter.bus = 42;
  expect_error([&] { prepare_study(wscc9(), so); }, "converter bus 42 is not a bus of");
  so.converter.bus = 5;
  expect_error([&] { prepare_study(wscc9(), so); }, "converter bus 5 of");
  so.converter.bus = 1;
  expect_error([&] { prepare_study(wscc9(), so); }, "converter bus 1 is the slack bus");
  const NetworkStudy s = prepare_study(wscc9(), {});
  MultiMachineOptions mo;
  mo.fault.bus = 10;  // the internal EMF node of G1
  expect_error([&] { simulate_multi_machine(s, mo); },
               "fault bus 10 is the internal EMF node of the generator at bus 1");
  mo.fault.bus = 99;
  expect_error([&] { simulate_multi_machine(s, mo); }, "fault bus 99 is not a bus of");
}

TEST(MultiMachine, OptionsValidateThemselvesWithUnits) {
  MultiMachineOptions mo;
  mo.fault.duration = 0;
  expect_error([&] { mo.validate("network"); }, "fault.duration must be in (0, 10] s, got 0");
  mo = {};
  mo.dt = 0.01;
  expect_error([&] { mo.validate("network"); }, "dt must be in (0, 1e-3] s");
  mo = {};
  mo.fault.rf_ohm = -1;
  expect_error([&] { mo.validate("network"); }, "fault.rf_ohm must be > 0 ohm");
  StudyOptions so;
  so.machines.inertia_s = 0;
  expect_error([&] { so.validate("network"); }, "machines.inertia_s must be > 0 s");
  so = {};
  so.converter.lvrt.i_max = NAN;
  expect_error([&] { so.validate("network"); }, "converter.lvrt.i_max must be > 0 p.u.");
  so = {};
  so.machines.xd_prime[3] = -0.1;
  expect_error([&] { so.validate("network"); }, "machines.xd_prime at bus 3 must be > 0 p.u.");
  expect_error([] { parse_extra_impedance("diagonal"); }, "got 'diagonal'");
  const NetworkStudy s = prepare_study(wscc9(), {});
  mo = {};
  mo.reset.omega_target = 40;  // 56.4 Hz, beyond the 55 Hz limiter
  expect_error([&] { simulate_multi_machine(s, mo); },
               "reset.omega_target 40 rad/s is outside the PLL limiter");
  StudyOptions fast_filter;
  fast_filter.converter.lvrt.t_measure = 5e-4;  // shorter than 10 steps of 1e-4 s
  mo = {};
  expect_error([&] { simulate_multi_machine(prepare_study(wscc9(), fast_filter), mo); },
               "dt must be <= converter.lvrt.t_measure / 10");
  ZubovLyapunovOptions zubov;
  zubov.degree = 50;
  expect_error([&] { make_thevenin_zubov_rule(s, zubov); },
               "network: zubov: degree must be 2..40, got 50");
  zubov = {};
  zubov.phi = {1, 0, -1};
  expect_error([&] { make_thevenin_zubov_rule(s, zubov); }, "zubov.phi must be positive definite");
}

}  // namespace
}  // namespace lyapkit
