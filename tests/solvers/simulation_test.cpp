// PLL-reset simulation (SPEC §5, paper Fig. 10/11) in both LVRT modes, checked against the
// §1 model (solvers/flow/cct.h, solvers/flow/classify.h, and an integration of SPEC §1 written
// here) where the dynamics are those of §1 (LVRT off, limiter off).
#include "solvers/gfl/simulation.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/units.h"
#include "solvers/flow/cct.h"
#include "solvers/flow/classify.h"
#include "solvers/flow/integrator.h"
#include "tests/expect_error.h"
#include "tests/flow_fixtures.h"

namespace lyapkit {
namespace {

// RK4 at 50 µs against dopri5 at rtol 1e-9 over ≤ 0.5 s: both far below this.
constexpr double kSameModelTolerance = 1e-5;
// The paper's state is PSCAD's at LVRT exit, 0.095 s after clearing, with its own LVRT; ours
// (lvrt off) is the §1 state at clearing. Only "close" is meaningful.
constexpr double kPaperDeltaTolerance = 0.3;  // rad
constexpr double kPaperOmegaTolerance = 2.0;  // rad/s

struct Case {
  std::unique_ptr<GflModel> model;
  std::unique_ptr<ResetTrigger> trigger;
};

class Simulation : public ::testing::Test {
 protected:
  // The Zubov V and its level cost seconds: build them once per grid strength for the suite.
  static const Case& system(double xc) {
    static std::map<double, Case> cache;
    auto it = cache.find(xc);
    if (it == cache.end()) {
      Params p;
      p.Xc = xc;
      Case c;
      c.model = std::make_unique<GflModel>(p);
      const FaultScenario scenario = gfl_scenario(*c.model);
      c.trigger = std::make_unique<ResetTrigger>(
          make_reset_trigger(scenario, build_zubov_lyapunov(scenario, {}, "simulate")));
      it = cache.emplace(xc, std::move(c)).first;
    }
    return it->second;
  }

  // The limiter follows the LVRT mode unless given, as in `lyapkit simulate`.
  static SimulationResult run(double xc, ResetMode mode, double duration, bool lvrt,
                              std::optional<bool> limiter = std::nullopt) {
    const Case& c = system(xc);
    SimulationOptions o;
    o.fault_duration = duration;
    o.reset.mode = mode;
    o.lvrt.enabled = lvrt;
    o.limiter.enabled = limiter.value_or(lvrt);
    return simulate(*c.model, *c.trigger, o);
  }

  // Independent verdict of the §1 model from the post-decision state (any SEP δ_s + 2πk).
  static Outcome section1_fate(double xc, const SimulationResult& r) {
    const Case& c = system(xc);
    const Vec2 x0 = r.reset_fired ? Vec2(r.state_after_reset) : Vec2(r.state_at_exit);
    return test::classify_post_fault(*c.model, x0);
  }
  static bool section1_settles(double xc, const SimulationResult& r) {
    return section1_fate(xc, r).settled;
  }
};

TEST_F(Simulation, LvrtOffStateAtClearingIsTheSectionOneClearingState) {
  const Case& c = system(0.36);
  const SimulationResult r = run(0.36, ResetMode::kNone, 0.27, false);
  const Vec2 want = clearing_state(gfl_scenario(*c.model), 0.27);
  EXPECT_NEAR(r.t_exit, 0.47, 1e-12);
  EXPECT_NEAR(r.state_at_exit[0], want[0], kSameModelTolerance);
  EXPECT_NEAR(r.state_at_exit[1], want[1], kSameModelTolerance);
  // Paper §V.B: (2.5036, 10.7548) in shifted δ at PSCAD's LVRT exit.
  EXPECT_NEAR(r.state_at_exit[0] - c.model->sep_delta(), 2.5036, kPaperDeltaTolerance);
  EXPECT_NEAR(r.state_at_exit[1], 10.7548, kPaperOmegaTolerance);
  EXPECT_NEAR(r.v_at_exit, c.trigger->value(want[0], want[1]), 1e-6 * r.v_at_exit);
}

TEST_F(Simulation, TriggerLevelIsThatOfTheZubovPipeline) {
  // Paper: c_zu = 0.558 (X_c = 0.36) and 0.334 (X_c = 0.6); ours comes from critical_level, and
  // the decision's level is the certified one, at most the sampled level.
  for (double xc : {0.36, 0.6}) {
    const ResetTrigger& t = *system(xc).trigger;
    ASSERT_TRUE(t.certified()) << t.certificate_message;
    EXPECT_GT(*t.level(), 0.0);
    EXPECT_LE(*t.level(), t.spec.level);
  }
  EXPECT_LT(system(0.36).trigger->value(system(0.36).model->sep_delta(), 0.0), 1e-12);
}

struct Expectation {
  double xc;
  ResetMode mode;
  double duration;
  bool synchronized;
};

// Fig. 10 and Fig. 11 (SPEC §5), plus a short fault that must not fire a reset.
const Expectation kPaperCases[] = {
    {0.36, ResetMode::kNone, 0.27, false},      {0.36, ResetMode::kOmega, 0.27, true},
    {0.36, ResetMode::kOmega, 1.0, true},       {0.6, ResetMode::kOmega, 0.232, false},
    {0.6, ResetMode::kOmegaDelta, 0.232, true}, {0.6, ResetMode::kOmegaDelta, 1.0, true},
};

TEST_F(Simulation, LvrtOffReproducesFigures10And11) {
  for (const auto& e : kPaperCases) {
    const SimulationResult r = run(e.xc, e.mode, e.duration, false);
    SCOPED_TRACE(::testing::Message() << "Xc " << e.xc << " reset " << reset_mode_name(e.mode)
                                      << " fault " << e.duration << " s: " << r.outcome);
    EXPECT_GT(r.v_at_exit, r.level);  // every case is judged unstable at exit
    EXPECT_TRUE(r.judged_unstable);
    EXPECT_EQ(r.reset_fired, e.mode != ResetMode::kNone);
    EXPECT_EQ(r.synchronized, e.synchronized);
    // The §1 model alone gives the same verdict, and the same SEP, from the post-decision
    // state.
    const Outcome fate = section1_fate(e.xc, r);
    EXPECT_EQ(fate.settled, e.synchronized);
    EXPECT_EQ(r.settled_sep_k.has_value(), e.synchronized);
    if (fate.settled && r.settled_sep_k) {
      EXPECT_EQ(*r.settled_sep_k, fate.sep_index);
    }
  }
}

TEST_F(Simulation, LvrtOnReproducesFigures10And11) {
  for (const auto& e : kPaperCases) {
    const SimulationResult r = run(e.xc, e.mode, e.duration, true);
    SCOPED_TRACE(::testing::Message()
                 << "Xc " << e.xc << " reset " << reset_mode_name(e.mode) << " fault " << e.duration
                 << " s: " << r.outcome << ", exit at " << r.t_exit << " state ("
                 << r.state_at_exit[0] << ", " << r.state_at_exit[1] << "), V " << r.v_at_exit);
    EXPECT_GT(r.t_exit, e.duration + 0.2 - 1e-9);
    EXPECT_TRUE(r.judged_unstable);
    EXPECT_EQ(r.reset_fired, e.mode != ResetMode::kNone);
    EXPECT_EQ(r.synchronized, e.synchronized);
  }
}

TEST_F(Simulation, VerdictsAndSettledSepDoNotDependOnTheStep) {
  // The README's outcomes are properties of the model, not of the 50 µs step: halving it or
  // doubling it keeps every verdict and the SEP (X_c = 0.6, 1 s, ω reset included, where the
  // converter locks on δ_s + 4·2π with LVRT on).
  const Expectation cases[] = {{0.36, ResetMode::kNone, 0.27, false},
                               {0.36, ResetMode::kOmega, 1.0, true},
                               {0.6, ResetMode::kOmega, 0.232, false},
                               {0.6, ResetMode::kOmega, 1.0, true}};
  for (const auto& e : cases) {
    const SimulationResult base = run(e.xc, e.mode, e.duration, true);
    for (const double dt : {2.5e-5, 1e-4}) {
      SCOPED_TRACE(::testing::Message() << "Xc " << e.xc << " reset " << reset_mode_name(e.mode)
                                        << " fault " << e.duration << " s, dt " << dt);
      const Case& c = system(e.xc);
      SimulationOptions o;
      o.fault_duration = e.duration;
      o.reset.mode = e.mode;
      o.dt = dt;
      const SimulationResult r = simulate(*c.model, *c.trigger, o);
      EXPECT_EQ(r.synchronized, e.synchronized) << r.outcome;
      EXPECT_EQ(r.settled_sep_k, base.settled_sep_k) << r.outcome;
    }
  }
}

TEST_F(Simulation, ShortFaultFiresNoResetAndStaysSynchronised) {
  for (bool lvrt : {false, true})
    for (double xc : {0.36, 0.6})
      for (ResetMode mode : {ResetMode::kOmega, ResetMode::kOmegaDelta}) {
        const SimulationResult r = run(xc, mode, 0.1, lvrt);
        SCOPED_TRACE(::testing::Message() << "lvrt " << lvrt << " Xc " << xc << ": " << r.outcome);
        EXPECT_LE(r.v_at_exit, r.level);
        EXPECT_FALSE(r.judged_unstable);
        EXPECT_FALSE(r.reset_fired);
        EXPECT_FALSE(r.reset_time.has_value());
        EXPECT_TRUE(r.synchronized);
        EXPECT_EQ(r.slips, 0);
        EXPECT_EQ(r.settled_sep_k, std::optional<int>(0));
      }
}

TEST_F(Simulation, OmegaResetSetsTheFrequencyAndKeepsTheAngle) {
  const SimulationResult r = run(0.36, ResetMode::kOmega, 0.27, false);
  ASSERT_TRUE(r.reset_fired);
  EXPECT_DOUBLE_EQ(*r.reset_time, r.t_exit);
  EXPECT_NEAR(r.state_after_reset[1], -2.0 * kPi, 1e-12);
  EXPECT_DOUBLE_EQ(r.state_after_reset[0], r.state_at_exit[0]);
  int pulses = 0;
  for (const auto& row : r.trace) pulses += row.reset;
  EXPECT_EQ(pulses, 1);  // one reset only
}

TEST_F(Simulation, OmegaDeltaResetRestartsFromTheGridReference) {
  const SimulationResult r = run(0.6, ResetMode::kOmegaDelta, 0.232, false);
  ASSERT_TRUE(r.reset_fired);
  EXPECT_DOUBLE_EQ(r.state_after_reset[0], 0.0);
  EXPECT_NEAR(r.state_after_reset[1], 0.0, 1e-12);
}

TEST_F(Simulation, WithoutResetTheFrequencyRunsToTheLimiterAndStaysBelowIt) {
  const SimulationResult r = run(0.36, ResetMode::kNone, 0.27, false, true);
  EXPECT_FALSE(r.synchronized);
  EXPECT_TRUE(r.limiter_reached);
  double f_max = 0;
  for (const auto& row : r.trace) f_max = std::max(f_max, row.f_hz);
  EXPECT_LE(f_max, 55.0 + 1e-9);
  EXPECT_GE(f_max, 55.0 - 1e-9);
}

TEST_F(Simulation, LvrtOffPostFaultTrajectoryIsSectionOnesEquationThree) {
  // Below the limiter, ω = K_p U_cq + x_I with a constant current is exactly eq. (3).
  const Case& c = system(0.36);
  const SimulationResult r = run(0.36, ResetMode::kNone, 0.1, false);
  const FaultScenario scenario = gfl_scenario(*c.model);
  const Vec2 x0 = clearing_state(scenario, 0.1);
  int compared = 0;
  for (const auto& row : r.trace) {
    if (std::abs(row.t - 1.3) > 1e-6 && std::abs(row.t - 0.8) > 1e-6) continue;
    ++compared;
    const Vec2 want = integrate(scenario.stage(Stage::kPostFault), x0, 0.3, row.t, {}).x;
    EXPECT_NEAR(row.delta, want[0], kSameModelTolerance) << "t = " << row.t;
    EXPECT_NEAR(row.omega, want[1], kSameModelTolerance) << "t = " << row.t;
  }
  EXPECT_EQ(compared, 2);
  EXPECT_FALSE(r.limiter_reached);
}

TEST_F(Simulation, LvrtCurrentFollowsTheDocumentedRule) {
  const SimulationResult r = run(0.36, ResetMode::kOmega, 0.27, true);
  const LvrtOptions lvrt;  // the defaults used by run()
  bool saw_lvrt = false;
  for (size_t k = 0; k < r.trace.size(); ++k) {
    const TraceRow& row = r.trace[k];
    EXPECT_LE(std::hypot(row.i_d, row.i_q), lvrt.i_max + 1e-12) << "t = " << row.t;
    if (row.lvrt) {
      saw_lvrt = true;
      EXPECT_GT(row.i_q, 0.0);  // voltage support during the dip
    } else {
      EXPECT_DOUBLE_EQ(row.i_q, 0.0);  // I_q0 = 0 for φ_I = 0
    }
    if (k > 0 && row.t > r.trace[k - 1].t) {  // the d-axis current rises on the ramp only
      EXPECT_LE(row.i_d - r.trace[k - 1].i_d, lvrt.id_ramp * (row.t - r.trace[k - 1].t) + 1e-9)
          << "t = " << row.t;
    }
  }
  EXPECT_TRUE(saw_lvrt);
  EXPECT_DOUBLE_EQ(r.trace.back().i_d, 1.0);  // recovered to I_c cos φ_I
  EXPECT_GT(r.t_exit, 0.47);                  // LVRT exit after clearing, not at it
}

TEST_F(Simulation, WithoutTheLimiterTheSectionOneFrequencyRunsAway) {
  // SPEC §1 has no frequency bound: after a 0.27 s fault without reset δ keeps slipping and
  // the PLL frequency passes 55 Hz.
  const SimulationResult r = run(0.36, ResetMode::kNone, 0.27, false);
  EXPECT_FALSE(r.synchronized);
  EXPECT_FALSE(r.limiter_reached);
  double f_max = 0;
  for (const auto& row : r.trace) f_max = std::max(f_max, row.f_hz);
  EXPECT_GT(f_max, 55.0);
  EXPECT_FALSE(section1_settles(0.36, r));
}

// SPEC §1 written out here from the text (not from lib/gfl/model.cpp): the stage quantities of
// eq. (2)/(3), RK4 on eq. (3) and the switching jumps at inception and clearing.
struct Section1Stage {
  double z1, t1, z2, t2, pm, pe, d, ug, ic, kp;
  Section1Stage(const Params& p, bool fault) {
    using C = std::complex<double>;
    C zl(p.Rl, p.Xl);
    const C zg(p.Rg, p.Xg), zc(p.Rc, p.Xc);
    if (fault) zl = zl * (p.Rf_ohm / 529.0) / (zl + p.Rf_ohm / 529.0);
    const C e1 = zl / (zg + zl), e2 = zl * zg / (zl + zg) + zc;
    z1 = std::abs(e1), t1 = std::arg(e1), z2 = std::abs(e2), t2 = std::arg(e2);
    ug = p.Ug, ic = p.Ic, kp = p.Kp;
    pm = p.Ki * z2 * p.Ic * std::sin(t2 + p.phi_I);
    pe = p.Ki * z1 * p.Ug;
    d = p.Kp * z1 * p.Ug;
  }
  double ucq(double delta) const { return z1 * ug * std::sin(t1 - delta) + z2 * ic * std::sin(t2); }
  Vec2 rhs(const Vec2& x) const {
    return {x[1], pm - pe * std::sin(x[0] - t1) - d * std::cos(x[0] - t1) * x[1]};
  }
};

Vec2 section1_clearing_state(const Params& p, double duration) {
  const Section1Stage pre(p, false), fault(p, true);
  Vec2 x(pre.t1 + std::asin(pre.pm / pre.pe), 0.0);
  x[1] += p.Kp * (fault.ucq(x[0]) - pre.ucq(x[0]));  // inception jump
  const int steps = 100000;                          // h = 10 µs for a 1 s fault
  const double h = duration / steps;
  for (int k = 0; k < steps; ++k) {
    const Vec2 k1 = fault.rhs(x), k2 = fault.rhs(x + h / 2 * k1), k3 = fault.rhs(x + h / 2 * k2),
               k4 = fault.rhs(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  x[1] += p.Kp * (pre.ucq(x[0]) - fault.ucq(x[0]));  // clearing jump
  return x;
}

TEST_F(Simulation, LvrtOffClearingStateAfterALongFaultIsSectionOnes) {
  // RK4 at 50 µs (the program, on the phasor PLL) against RK4 at 10 µs (here, on eq. (3)):
  // both agree to below 1e-8 at δ ≈ 22–37 rad, ω ≈ 41–76 rad/s (RK4's global error is
  // O(h⁴)); 1e-7 leaves room for the platform's libm and is far below any physical digit.
  constexpr double kStepTolerance = 1e-7;
  // The issue quotes the §1 clearing states to two decimals.
  constexpr double kQuotedTolerance = 0.005;
  struct Quoted {
    double xc, delta, omega;
  };
  for (const Quoted q : {Quoted{0.36, 22.01, 40.96}, Quoted{0.6, 36.77, 75.85}}) {
    SCOPED_TRACE(::testing::Message() << "Xc " << q.xc);
    const SimulationResult r = run(q.xc, ResetMode::kNone, 1.0, false);
    Params p;
    p.Xc = q.xc;
    const Vec2 want = section1_clearing_state(p, 1.0);
    EXPECT_NEAR(r.t_exit, 1.2, 1e-12);  // LVRT off: the decision is at clearing
    EXPECT_NEAR(r.state_at_exit[0], want[0], kStepTolerance);
    EXPECT_NEAR(r.state_at_exit[1], want[1], kStepTolerance);
    EXPECT_NEAR(want[0], q.delta, kQuotedTolerance);
    EXPECT_NEAR(want[1], q.omega, kQuotedTolerance);
    // With the limiter the PLL frequency was clamped during the fault: another state.
    const SimulationResult limited = run(q.xc, ResetMode::kNone, 1.0, false, true);
    EXPECT_GT(std::abs(limited.state_at_exit[1] - want[1]), 1.0);
    EXPECT_TRUE(limited.limiter_reached);
  }
}

TEST_F(Simulation, SlipsAreCountedAfterTheResetAndTheSettledSepIsNamed) {
  const Case& weak = system(0.6);
  const double sep = weak.model->sep_delta();
  auto k_of = [sep](double delta) { return int(std::lround((delta - sep) / (2.0 * kPi))); };

  // X_c = 0.6, 1 s, ω reset, §1: the PLL turned during the fault; after the reset it settles
  // on the SEP nearest to its angle, δ_s + 2πk with k ≠ 0, as the §1 model says.
  const SimulationResult slipped = run(0.6, ResetMode::kOmega, 1.0, false);
  ASSERT_TRUE(slipped.synchronized) << slipped.outcome;
  ASSERT_TRUE(slipped.settled_sep_k.has_value());
  const Outcome fate = section1_fate(0.6, slipped);
  ASSERT_TRUE(fate.settled);
  EXPECT_EQ(*slipped.settled_sep_k, fate.sep_index);
  EXPECT_NE(fate.sep_index, 0);
  EXPECT_TRUE(slipped.slips_from_reset);
  EXPECT_EQ(slipped.slips, std::abs(fate.sep_index - k_of(slipped.state_after_reset[0])));
  EXPECT_NE(slipped.outcome.find(fmt::format("delta_s {:+d}*2pi", fate.sep_index)),
            std::string::npos)
      << slipped.outcome;
  EXPECT_EQ(slipped.outcome.find("original SEP delta_s"), std::string::npos) << slipped.outcome;

  // The ω&δ reset restarts from the grid reference: back on the original SEP.
  const SimulationResult back = run(0.6, ResetMode::kOmegaDelta, 1.0, false);
  ASSERT_TRUE(back.settled_sep_k.has_value());
  EXPECT_EQ(*back.settled_sep_k, 0);
  EXPECT_EQ(back.slips, 0);
  EXPECT_NE(back.outcome.find("synchronised on the original SEP delta_s"), std::string::npos);

  // Loss of synchronism: no SEP, the slips after clearing counted to t_end from δ itself.
  const SimulationResult lost = run(0.6, ResetMode::kNone, 0.232, false);
  EXPECT_FALSE(lost.synchronized);
  EXPECT_FALSE(lost.settled_sep_k.has_value());
  EXPECT_FALSE(lost.slips_from_reset);
  EXPECT_EQ(lost.slips, std::abs(k_of(lost.final_state[0]) - k_of(lost.state_at_exit[0])));
  EXPECT_GT(lost.slips, 10);
  EXPECT_NE(lost.outcome.find("loss of synchronism"), std::string::npos);
}

TEST_F(Simulation, ValidateNamesTheFieldForEveryBadValue) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    std::function<void(SimulationOptions&)> set;
    std::string message;
  };
  const std::vector<Bad> cases = {
      {[](SimulationOptions& o) { o.fault_duration = -1; }, "fault_duration must be"},
      {[&](SimulationOptions& o) { o.fault_duration = nan; }, "fault_duration must be"},
      {[&](SimulationOptions& o) { o.fault_start = inf; }, "fault_start must be"},
      {[&](SimulationOptions& o) { o.t_end = inf; }, "t_end must be"},
      {[](SimulationOptions& o) { o.t_end = 0.5; }, "t_end must be at least settle.window"},
      {[](SimulationOptions& o) { o.dt = 1e-300; },
       "dt must be a finite number in [1e-06, 0.001] s"},
      {[](SimulationOptions& o) { o.dt = 2e-3; }, "dt must be"},
      {[&](SimulationOptions& o) { o.dt = nan; }, "dt must be"},
      {[](SimulationOptions& o) { o.t_end = 600, o.dt = 1e-6; },
       "t_end / dt = 6e+08 steps exceeds the work budget"},
      {[](SimulationOptions& o) { o.trace_interval = 1e-9; }, "trace_interval must be"},
      {[](SimulationOptions& o) { o.t_end = 600, o.dt = 1e-4, o.trace_interval = 1e-4; },
       "trace_interval must be at least t_end / 1e+06 rows"},
      {[&](SimulationOptions& o) { o.limiter.f_max_hz = inf; }, "limiter.f_max_hz must be"},
      {[](SimulationOptions& o) { o.limiter.f_max_hz = 50; }, "limiter.f_max_hz must be"},
      {[&](SimulationOptions& o) { o.limiter.f_min_hz = -inf; }, "limiter.f_min_hz must be"},
      {[](SimulationOptions& o) { o.limiter.f_min_hz = -1; }, "limiter.f_min_hz must be"},
      {[](SimulationOptions& o) { o.reset.omega_cr = -100; }, "reset.omega_cr must be"},
      {[](SimulationOptions& o) { o.limiter.enabled = false, o.reset.omega_cr = -1000; },
       "reset.omega_cr must be"},
      {[&](SimulationOptions& o) { o.reset.omega_cr = nan; }, "reset.omega_cr must be"},
      {[&](SimulationOptions& o) { o.reset.omega_after_delta = inf; },
       "reset.omega_after_delta must be"},
      {[&](SimulationOptions& o) { o.lvrt.k_q = inf; },
       "lvrt.k_q must be a finite number >= 0 p.u. per p.u. of dip, got inf"},
      {[](SimulationOptions& o) { o.lvrt.k_q = -1; }, "lvrt.k_q must be"},
      {[&](SimulationOptions& o) { o.lvrt.enabled = false, o.lvrt.k_q = nan; }, "lvrt.k_q must be"},
      {[&](SimulationOptions& o) { o.lvrt.i_max = inf; }, "lvrt.i_max must be"},
      {[](SimulationOptions& o) { o.lvrt.i_max = 0; }, "lvrt.i_max must be"},
      {[&](SimulationOptions& o) { o.lvrt.id_ramp = inf; }, "lvrt.id_ramp must be"},
      {[&](SimulationOptions& o) { o.lvrt.u_threshold = nan; }, "lvrt.u_threshold must be"},
      {[&](SimulationOptions& o) { o.lvrt.t_measure = inf; }, "lvrt.t_measure must be"},
      {[](SimulationOptions& o) { o.lvrt.t_measure = 1e-4; }, "lvrt.t_measure must be"},
      {[&](SimulationOptions& o) { o.settle.window = inf; }, "settle.window must be"},
      {[](SimulationOptions& o) { o.settle.omega_tol = 0; }, "settle.omega_tol must be"},
      {[&](SimulationOptions& o) { o.settle.delta_tol = nan; }, "settle.delta_tol must be"},
  };
  const Case& c = system(0.36);
  for (const Bad& bad : cases) {
    SimulationOptions o;
    bad.set(o);
    SCOPED_TRACE(bad.message);
    test::expect_error([&] { o.validate("simulate"); }, "simulate: " + bad.message);
    test::expect_error([&] { simulate(*c.model, *c.trigger, o); }, bad.message);
  }
  EXPECT_THROW(parse_reset_mode("both"), Error);
}

TEST_F(Simulation, DocumentedStepLimitsAreAccepted) {
  const Case& c = system(0.36);
  for (const double dt : {kMaxSimulationStep, 5e-5}) {
    SimulationOptions o;
    o.dt = dt;
    o.fault_duration = 0.27;
    o.reset.mode = ResetMode::kOmega;
    EXPECT_NO_THROW(o.validate("simulate")) << dt;
    EXPECT_TRUE(simulate(*c.model, *c.trigger, o).synchronized) << dt;
  }
  SimulationOptions o;
  o.dt = kMinSimulationStep;
  EXPECT_NO_THROW(o.validate("simulate"));  // 6e6 steps: within the budget
}

TEST(SimulationTrace, CsvHasTheHeaderAndOneLinePerRow) {
  const std::vector<TraceRow> rows = {{0.0, 1.0, 0.5, 0.0, 50.0, false, false, false, 1.0, 0.0},
                                      {0.5, 0.25, 1.5, 6.2832, 51.0, true, true, true, 0.5, 1.0}};
  EXPECT_EQ(trace_csv(rows),
            "t,U_c,delta,omega,f_hz,reset,lvrt,fault,i_d,i_q\n"
            "0.000000,1.000000,0.500000,0.000000,50.000000,0,0,0,1.000000,0.000000\n"
            "0.500000,0.250000,1.500000,6.283200,51.000000,1,1,1,0.500000,1.000000\n");
}

}  // namespace
}  // namespace lyapkit
