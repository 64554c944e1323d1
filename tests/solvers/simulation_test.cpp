// PLL-reset simulation (SPEC §5, paper Fig. 10/11) in both LVRT modes, checked against the
// §1 model (solvers/cct.h, solvers/classify.h) where the dynamics are those of §1.
#include "solvers/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "lib/error.h"
#include "lib/units.h"
#include "solvers/cct.h"
#include "solvers/classify.h"
#include "solvers/integrator.h"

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
      c.trigger = std::make_unique<ResetTrigger>(make_zubov_trigger(*c.model));
      it = cache.emplace(xc, std::move(c)).first;
    }
    return it->second;
  }

  static SimulationResult run(double xc, ResetMode mode, double duration, bool lvrt) {
    const Case& c = system(xc);
    SimulationOptions o;
    o.fault_duration = duration;
    o.reset.mode = mode;
    o.lvrt.enabled = lvrt;
    return simulate(*c.model, *c.trigger, o);
  }

  // Independent verdict of the §1 model from the post-decision state (any SEP δ_s + 2πk).
  static bool section1_settles(double xc, const SimulationResult& r) {
    const Case& c = system(xc);
    const Vec2 x0 = r.reset_fired ? Vec2(r.state_after_reset) : Vec2(r.state_at_exit);
    return classify(c.model->stage(Stage::kPostFault), c.model->sep_delta(), x0).settled;
  }
};

TEST_F(Simulation, LvrtOffStateAtClearingIsTheSectionOneClearingState) {
  const Case& c = system(0.36);
  const SimulationResult r = run(0.36, ResetMode::kNone, 0.27, false);
  const Vec2 want = clearing_state(*c.model, 0.27);
  EXPECT_NEAR(r.t_exit, 0.47, 1e-12);
  EXPECT_NEAR(r.state_at_exit[0], want[0], kSameModelTolerance);
  EXPECT_NEAR(r.state_at_exit[1], want[1], kSameModelTolerance);
  // Paper §V.B: (2.5036, 10.7548) in shifted δ at PSCAD's LVRT exit.
  EXPECT_NEAR(r.state_at_exit[0] - c.model->sep_delta(), 2.5036, kPaperDeltaTolerance);
  EXPECT_NEAR(r.state_at_exit[1], 10.7548, kPaperOmegaTolerance);
  EXPECT_NEAR(r.v_at_exit, c.trigger->value(want[0], want[1]), 1e-6 * r.v_at_exit);
}

TEST_F(Simulation, TriggerLevelIsThatOfTheZubovPipeline) {
  // Paper: c_zu = 0.558 (X_c = 0.36) and 0.334 (X_c = 0.6); ours comes from critical_level.
  EXPECT_GT(system(0.36).trigger->region.c, 0.0);
  EXPECT_GT(system(0.6).trigger->region.c, 0.0);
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
    // The §1 model alone gives the same verdict from the post-decision state.
    EXPECT_EQ(section1_settles(e.xc, r), e.synchronized);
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
  const SimulationResult r = run(0.36, ResetMode::kNone, 0.27, false);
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
  const StageModel& post = c.model->stage(Stage::kPostFault);
  const Vec2 x0 = clearing_state(*c.model, 0.1);
  int compared = 0;
  for (const auto& row : r.trace) {
    if (std::abs(row.t - 1.3) > 1e-6 && std::abs(row.t - 0.8) > 1e-6) continue;
    ++compared;
    const Vec2 want =
        integrate([&post](const Vec2& x) { return post.rhs(x); }, x0, 0.3, row.t, {}).x;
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

TEST_F(Simulation, RejectsBadOptions) {
  const Case& c = system(0.36);
  SimulationOptions o;
  o.fault_duration = -1;
  EXPECT_THROW(simulate(*c.model, *c.trigger, o), Error);
  o.fault_duration = 0.1;
  o.reset.omega_cr = -100;  // below the 45 Hz limiter
  EXPECT_THROW(simulate(*c.model, *c.trigger, o), Error);
  EXPECT_THROW(parse_reset_mode("both"), Error);
}

}  // namespace
}  // namespace lyapkit
