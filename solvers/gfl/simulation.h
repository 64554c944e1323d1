// Time-domain phasor simulation of the system of Fig. 1 with the PLL as it is built (SPEC §5,
// paper §III.B): PI on U_cq with integrator x_I (ω = K_p U_cq + x_I, dx_I/dt = K_i U_cq),
// angle integrator dδ/dt = ω, a frequency limiter with anti-windup and an LVRT current rule
// (solvers/gfl/converter_control.h), the network solved as phasors each step (U_c = Z_eq1 U_g +
// Z_eq2 I_c, eq. (1)) and the Lyapunov-triggered one-shot PLL reset of Fig. 5/6. With the LVRT rule
// and the limiter off, the fault-on and post-fault dynamics are exactly those of SPEC §1 (both
// switching jumps included, since δ and x_I are continuous while U_cq changes).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "lib/units.h"
#include "solvers/gfl/converter_control.h"
#include "solvers/gfl/reset_trigger.h"

namespace lyapkit {

enum class ResetMode {
  kNone,
  kOmega,       // integrator set so that ω = omega_cr; δ unchanged
  kOmegaDelta,  // angle hold: δ restarts from 0 (grid reference), integrator set so ω = 0
};
const char* reset_mode_name(ResetMode mode);
// "none" | "omega" | "omega-delta"; throws Error("WHERE must be none, omega or omega-delta, got
// 'TEXT'"), `where` naming the function and the field ("network: reset").
ResetMode parse_reset_mode(const std::string& text,
                           const std::string& where = "simulate: reset.mode");

struct ResetOptions {
  ResetMode mode = ResetMode::kNone;
  double omega_cr = -2.0 * kPi;    // rad/s, ω reset target (paper: −2π, i.e. 49 Hz)
  double omega_after_delta = 0.0;  // rad/s, ω target of the ω&δ reset (paper: 0)
};

// Synchronised = over the last `window` s of the run |ω| < omega_tol and δ varies by less
// than delta_tol: the PLL is locked on an equilibrium, δ_s + 2πk for any k (the PLL angle
// only matters modulo 2π; with LVRT still active at the end, the equilibrium of the LVRT
// current, reported as final_offset). Otherwise loss of synchronism (LOS): the frequency
// runs to the limiter or δ keeps slipping.
struct SettleOptions {
  double window = 0.5;      // s
  double omega_tol = 0.05;  // rad/s
  double delta_tol = 0.01;  // rad
};

// Limits of SimulationOptions::validate() (every value must also be finite).
inline constexpr double kMinSimulationStep = 1e-6;     // s, smallest dt
inline constexpr double kMaxSimulationStep = 1e-3;     // s, largest dt
inline constexpr double kMaxSimulationTime = 600.0;    // s, latest t_end
inline constexpr double kMaxSimulationSteps = 2e7;     // t_end / dt, the work budget (≈ 10 s)
inline constexpr double kMaxTraceRows = 1e6;           // t_end / trace_interval (≈ 80 MB)
inline constexpr int kMinFilterSteps = 4;              // lvrt.t_measure ≥ this many dt (RK4)
inline constexpr double kMaxResetFrequencyHz = 100.0;  // reset targets: 0 … 100 Hz

struct SimulationOptions {
  double fault_start = 0.2;      // s, >= 0
  double fault_duration = 0.1;   // s, > 0
  double t_end = 6.0;            // s, >= clearing + settle.window, <= kMaxSimulationTime
  double dt = 5e-5;              // s, fixed RK4 step (fault instants are step boundaries)
  double trace_interval = 1e-3;  // s between trace rows, in [dt, t_end] (events get a row)
  PllLimiterOptions limiter;
  LvrtOptions lvrt;
  ResetOptions reset;
  SettleOptions settle;

  // Throws Error("WHERE: FIELD must be ..., got VALUE") naming the first field (as
  // written here, e.g. lvrt.k_q) that is not finite or is out of its range, or when
  // t_end / dt exceeds kMaxSimulationSteps (or t_end / trace_interval kMaxTraceRows).
  // Checked by simulate() before any work.
  void validate(const char* where) const;
};

// One row of the trace: time, PCC voltage, PLL angle (absolute, rad) and frequency.
struct TraceRow {
  double t, uc, delta, omega, f_hz;
  bool reset;  // the reset pulse (only on the row of the reset instant)
  bool lvrt, fault;
  double i_d, i_q;  // converter current in the PLL frame, p.u. (i_q > 0: voltage support)
};

struct SimulationResult {
  bool decided = false;  // a decision instant was reached (LVRT exited after clearing)
  bool synchronized = false;
  // Says which of: synchronised on the original SEP; synchronised on δ_s + 2πk, k ≠ 0
  // (after pole slips); loss of synchronism; not settled. With the slips and where counted.
  std::string outcome;
  // 2π pole slips after the reset (after clearing when none fired): |k(δ_end) − k(δ_ref)|,
  // k(δ) = round((δ − δ_s)/2π) the index of the nearest SEP δ_s + 2πk, δ_ref the angle just
  // after the reset or at clearing. Counted to t_end when not synchronised.
  int slips = 0;
  bool slips_from_reset = false;     // δ_ref is the angle after the reset (else at clearing)
  std::optional<int> settled_sep_k;  // k of the SEP δ_s + 2πk it settled on; empty if not
  double t_exit = 0;                 // s, the decision instant: first LVRT exit at/after clearing
  Eigen::Vector2d state_at_exit = Eigen::Vector2d::Zero();  // (δ absolute, ω) at t_exit
  double v_at_exit = 0;
  std::optional<double> level;   // the trigger's decision level (ResetTrigger::level)
  bool judged_unstable = false;  // trigger.fires() at the decision instant
  bool reset_fired = false;
  std::optional<double> reset_time;
  Eigen::Vector2d state_after_reset = Eigen::Vector2d::Zero();  // (δ, ω) just after the reset
  bool limiter_reached = false;  // the PLL frequency hit a limit after the decision instant
  Eigen::Vector2d final_state = Eigen::Vector2d::Zero();
  double final_offset = 0;  // wrap(δ_end − δ_s), rad
  bool lvrt_at_end = false;
  double pre_fault_uc = 0;  // |U_c| at the pre-fault SEP, p.u. (LVRT active if below threshold)
  std::vector<TraceRow> trace;
};

// Runs pre-fault steady state from the post-fault SEP (t = 0), the fault from fault_start for
// fault_duration, then post-fault to t_end. Throws Error for invalid options
// (options.validate("simulate")) and if the state or V at the decision instant becomes non-finite.
SimulationResult simulate(const GflModel& model, const ResetTrigger& trigger,
                          const SimulationOptions& options);

// The trace as CSV text: header t,U_c,delta,omega,f_hz,reset,lvrt,fault,i_d,i_q and one line
// per row (write it with lib/atomic_file.h).
std::string trace_csv(const std::vector<TraceRow>& trace);

}  // namespace lyapkit
