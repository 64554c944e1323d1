// The converter's PLL and LVRT current rule as `simulate` specifies them (solvers/simulation.h:
// PllLimiterOptions, LvrtOptions), written as small functions of the instantaneous values so
// that a multi-machine simulation steps them on its own state.
#pragma once

#include "solvers/simulation.h"

namespace lyapkit {

// The PLL output ω = K_p U_cq + x_I through the frequency limiter, with the anti-windup hold
// of PllLimiterOptions (the integrator stops while clamped and U_cq pushes further out).
struct PllOutput {
  double omega_raw = 0, omega = 0;  // rad/s, before and after the limiter
  bool hold = false;
};
PllOutput pll_output(double kp, double x_i, double ucq, const PllLimiterOptions& limiter);

// The current reference in the PLL frame, p.u. on the converter rating (i_q > 0 supports the
// voltage). With LVRT active: i_q = clamp(k_q (u_threshold − U) + i_q0, ±i_max) and
// i_d = min(i_d_available, sqrt(i_max² − i_q²)); otherwise (i_d_available, i_q0).
// `i_d_available` is the ramp state: the active current may drop at once but rises at
// id_ramp p.u./s (advance it with ramp_active_current).
struct ConverterCurrent {
  double i_d = 0, i_q = 0;
};
ConverterCurrent lvrt_current(const LvrtOptions& lvrt, bool active, double u_measured,
                              double i_d_available, double i_q0);
// The ramp state after a step of h s in which the converter drew `drawn` (LVRT's d-axis rule).
double ramp_active_current(const LvrtOptions& lvrt, double drawn, double i_d0, double h);
// Whether LVRT is active at the measured voltage: entry below u_threshold, exit when the
// voltage is back at u_threshold (never, when LVRT is disabled).
bool lvrt_active(const LvrtOptions& lvrt, double u_measured);

}  // namespace lyapkit
