// solvers/gfl/converter_control.h: the PLL limiter with anti-windup and the LVRT current rule of
// SPEC §5, shared by `simulate` and `network`, against the rule worked out by hand.
#include "solvers/gfl/converter_control.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lib/units.h"

namespace lyapkit {
namespace {

constexpr double kRounding = 1e-12;  // the same few operations in double

TEST(ConverterControl, LimiterOffPassesThePiOutputThrough) {
  PllLimiterOptions off;
  off.enabled = false;
  const PllOutput p = pll_output(20, 1000, 0.5, off);
  EXPECT_EQ(p.omega_raw, 1010.0);
  EXPECT_EQ(p.omega, 1010.0);
  EXPECT_FALSE(p.hold);
}

TEST(ConverterControl, LimiterClampsAndHoldsOnlyWhenUcqPushesFurtherOut) {
  const PllLimiterOptions on;                        // 45 … 55 Hz
  const double w_max = 2 * kPi * 5, w_min = -w_max;  // ω = 2π(f − 50)
  PllOutput p = pll_output(20, 30, 0.5, on);         // raw 40 rad/s, U_cq > 0: further out
  EXPECT_EQ(p.omega_raw, 40.0);
  EXPECT_NEAR(p.omega, w_max, kRounding);
  EXPECT_TRUE(p.hold);
  p = pll_output(20, 50, -0.5, on);  // raw 40 rad/s, U_cq < 0 pulls back: integrator runs
  EXPECT_NEAR(p.omega, w_max, kRounding);
  EXPECT_FALSE(p.hold);
  p = pll_output(20, -30, -0.5, on);  // raw −40 rad/s below 45 Hz, pushed further down
  EXPECT_NEAR(p.omega, w_min, kRounding);
  EXPECT_TRUE(p.hold);
  p = pll_output(20, 1, 0.5, on);  // inside the band
  EXPECT_EQ(p.omega, 11.0);
  EXPECT_FALSE(p.hold);
}

TEST(ConverterControl, LvrtSupportsTheVoltageWithinTheCurrentLimit) {
  const LvrtOptions lvrt;  // U_th 0.9, k_q 1.5, i_max 1.2
  // U = 0.5: I_q = 1.5 (0.9 − 0.5) + 0.1 = 0.7; I_d ≤ sqrt(1.2² − 0.7²) = sqrt(0.95).
  ConverterCurrent c = lvrt_current(lvrt, true, 0.5, 1.0, 0.1);
  EXPECT_NEAR(c.i_q, 0.7, kRounding);
  EXPECT_NEAR(c.i_d, std::sqrt(0.95), kRounding);
  c = lvrt_current(lvrt, true, 0.5, 0.9, 0.1);  // the ramp state is below the limit
  EXPECT_EQ(c.i_d, 0.9);
  c = lvrt_current(lvrt, true, 0.0, 1.0, 0.1);  // 1.45 clamped to i_max: no active current
  EXPECT_EQ(c.i_q, 1.2);
  EXPECT_NEAR(c.i_d, 0.0, kRounding);
  c = lvrt_current(lvrt, false, 0.5, 0.8, 0.1);  // inactive: the pre-fault reactive current
  EXPECT_EQ(c.i_d, 0.8);
  EXPECT_EQ(c.i_q, 0.1);
  LvrtOptions off;
  off.enabled = false;
  c = lvrt_current(off, true, 0.5, 0.8, 0.1);
  EXPECT_EQ(c.i_d, 0.8);
  EXPECT_EQ(c.i_q, 0.1);
}

TEST(ConverterControl, ActiveCurrentRisesOnTheRampAndLvrtExitsAtTheThreshold) {
  const LvrtOptions lvrt;                                                  // 10 p.u./s
  EXPECT_NEAR(ramp_active_current(lvrt, 0.5, 0.9, 0.01), 0.6, kRounding);  // 0.5 + 10 · 0.01
  EXPECT_EQ(ramp_active_current(lvrt, 0.85, 0.9, 0.01), 0.9);              // never above I_d0
  EXPECT_TRUE(lvrt_active(lvrt, 0.8999));
  EXPECT_FALSE(lvrt_active(lvrt, 0.9));  // back at u_threshold: exit
  LvrtOptions off;
  off.enabled = false;
  EXPECT_EQ(ramp_active_current(off, 0.5, 0.9, 0.01), 0.9);
  EXPECT_FALSE(lvrt_active(off, 0.1));
}

}  // namespace
}  // namespace lyapkit
