// The converter's controls shared by `simulate` (solvers/gfl/simulation.h) and the multi-machine
// case (solvers/network/multi_machine.h): the PLL frequency limiter with anti-windup and the
// grid-code LVRT current rule (SPEC §5), as small functions of the instantaneous values so that
// each simulator steps them on its own state.
#pragma once

namespace lyapkit {

// Frequency limiter of the PLL output: f_min ≤ f ≤ f_max (Hz, ω = 2π(f − 50)). While the
// output is clamped and U_cq would drive it further out, the integrator is held (anti-windup).
// With enabled = false the output is ω = K_p U_cq + x_I unclamped (SPEC §1). `lyapkit simulate`
// turns it on with LVRT on and off with LVRT off unless --limiter says otherwise.
struct PllLimiterOptions {
  bool enabled = true;
  double f_max_hz = 55.0;  // > 50 Hz
  double f_min_hz = 45.0;  // in [0, 50) Hz
};

// Grid-code style LVRT (the paper does not specify its own; SPEC §5). With U the measured PCC
// voltage (|U_c| through a first-order filter, time constant t_measure):
//  - active while U < u_threshold; exit when U rises back to u_threshold;
//  - during LVRT the voltage-supporting reactive current is I_q = min(k_q (u_threshold − U)
//    + I_q0, i_max) (I_q0 = −I_c sin φ_I, the pre-fault value; the current then lags the PLL
//    d-axis), and the active current is cut to I_d ≤ sqrt(i_max² − I_q²);
//  - the active current may drop instantly but rises at most at id_ramp p.u./s (the d-axis
//    recovery ramp towards I_d0 = I_c cos φ_I); after exit I_q returns to I_q0.
// With enabled = false the current is I_c∠φ_I throughout (SPEC §1) and the "exit" is the
// clearing instant; with the limiter off as well, the run is exactly the §1 model. Sensitivity:
// with k_q = 2 (VDE-style) the current is almost all reactive during the dip, the PLL barely
// accelerates, and X_c = 0.36 with a 0.27 s fault survives even without a reset (the paper's PSCAD
// loses synchronism); k_q = 1.5 reproduces the verdicts of Fig. 10/11 with i_max = 1.1 or 1.2
// (README, PLL-reset scenarios).
struct LvrtOptions {
  bool enabled = true;
  double u_threshold = 0.9;  // p.u.
  double k_q = 1.5;          // p.u. current per p.u. dip (GB/T 19964-2012: I_q ≥ 1.5(0.9 − U))
  double i_max = 1.2;        // p.u. current limit (converter short-time overcurrent rating)
  double id_ramp = 10.0;     // p.u./s
  double t_measure = 0.005;  // s
};

// The PLL output ω = K_p U_cq + x_I (rad/s) through the limiter (unclamped when it is
// disabled), and whether the anti-windup holds the integrator.
struct PllOutput {
  double omega_raw = 0, omega = 0;  // rad/s, before and after the limiter
  bool hold = false;
};
PllOutput pll_output(double kp, double x_i, double ucq, const PllLimiterOptions& limiter);

// The current reference in the PLL frame, p.u. on the converter rating (i_q > 0 supports the
// voltage). With LVRT enabled and active: i_q = clamp(k_q (u_threshold − U) + i_q0, ±i_max) and
// i_d = min(i_d_available, sqrt(i_max² − i_q²)); otherwise (i_d_available, i_q0).
// `i_d_available` is the ramp state: the active current may drop at once but rises at
// id_ramp p.u./s (advance it with ramp_active_current).
struct ConverterCurrent {
  double i_d = 0, i_q = 0;
};
ConverterCurrent lvrt_current(const LvrtOptions& lvrt, bool active, double u_measured,
                              double i_d_available, double i_q0);
// The ramp state after a step of h s in which the converter drew `drawn` p.u. (i_d0 when LVRT
// is disabled).
double ramp_active_current(const LvrtOptions& lvrt, double drawn, double i_d0, double h);
// Whether LVRT is active at the measured voltage U p.u.: entry below u_threshold, exit when the
// voltage is back at u_threshold (never, when LVRT is disabled).
bool lvrt_active(const LvrtOptions& lvrt, double u_measured);

}  // namespace lyapkit
