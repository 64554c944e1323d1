// Phasor-domain (RMS) simulation of a NetworkStudy (paper §V.C, SPEC §6): classical machines
// and the converter's PLL, LVRT and limiter integrated by fixed-step RK4; at every derivative
// evaluation the linear network (impedance loads, machines' x'd, the fault shunt) is solved for
// the node voltages by one sparse complex LU solve with the stage's factorisation. A
// three-phase fault through R_f at one bus, then the PLL reset a fixed delay after clearing.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "solvers/gfl/simulation.h"
#include "solvers/network/study.h"

namespace lyapkit {

struct NetworkFaultOptions {
  int bus = 7;
  double start = 0.2;     // s
  double duration = 0.1;  // s
  double rf_ohm = 1.0;    // Ω, on the fault bus's BASE_KV
};

// When the reset fires: `delay` s after clearing (the paper), or then only if the state is
// outside the Zubov region of the Thevenin equivalent taken at clearing (solvers/network/
// thevenin_trigger.h).
enum class NetworkTrigger { kDelay, kLyapunov };
const char* network_trigger_name(NetworkTrigger trigger);
NetworkTrigger parse_network_trigger(const std::string& text);

struct NetworkResetOptions {
  ResetMode mode = ResetMode::kNone;
  double delay = 0.02;        // s after clearing
  double omega_target = 0.0;  // rad/s, ω_c after an ω or ω&δ reset (paper: 0)
  double delta_target = 0.0;  // rad, δ_c after an ω&δ reset (the pre-fault slack angle frame)
  NetworkTrigger trigger = NetworkTrigger::kDelay;
};

// Synchronised = over the last `window` s, the PLL angle relative to the machines' centre of
// inertia varies by less than `angle_band` rad and |ω_c − ω_COI| < omega_tol rad/s, no
// machine's rotor angle relative to the centre of inertia exceeds π, and the PLL is back on its
// original equilibrium: δ_c − δ_COI ends within π of its pre-fault value (as in SPEC §3, a 2π
// slip followed by resynchronisation is a loss of synchronism).
struct NetworkSettleOptions {
  double window = 1.0;      // s
  double angle_band = 0.5;  // rad
  double omega_tol = 1.0;   // rad/s
};

struct MultiMachineOptions {
  NetworkFaultOptions fault;
  NetworkResetOptions reset;
  NetworkSettleOptions settle;
  double t_end = 5.0;            // s
  double dt = 1e-4;              // s, fixed RK4 step (events are step boundaries)
  double trace_interval = 1e-3;  // s between trace rows
  double deviation_delay = 0.1;  // s after clearing from which deviations are measured
  // Throws Error naming the field, with units.
  void validate(const char* where) const;
};

// One trace row. Angles rad (synchronous frame at 50 Hz, pre-fault slack at 0), ω rad/s.
struct NetworkTraceRow {
  double t, u, p, q;          // converter bus |U| p.u., delivered P and Q p.u. on the base MVA
  double delta, omega, f_hz;  // PLL
  double omega_coi, delta_coi;
  double i_d, i_q;  // converter current, p.u. on its rating
  bool fault, lvrt, reset;
};

// The decision of the Lyapunov trigger, as it is told the state at the reset instant.
struct TriggerDecision {
  bool fire = true;
  double value = 0;             // V at the state
  std::optional<double> level;  // the certified level; empty: none certified (then fire)
  std::string message;
};
// Called at clearing + delay with the state at clearing (machines' EMFs) and the PLL state at
// the decision instant; only for NetworkTrigger::kLyapunov.
using TriggerRule = std::function<TriggerDecision(const std::vector<Complex>& emf_at_clearing,
                                                  double delta_c, double omega_c)>;

struct MultiMachineResult {
  bool synchronized = false;
  bool machines_synchronized = false;
  std::string outcome;
  double pre_fault_delta = 0;        // δ_c at the operating point, rad
  double final_delta = 0;            // δ_c at t_end, wrapped to (−π, π], rad
  double max_voltage_deviation = 0;  // max |U − U_0| at the converter bus, p.u.
  double max_power_deviation = 0;    // max |P − P_0| of the converter, p.u. on the base MVA
  bool limiter_reached = false;
  int slips = 0;  // k: δ_c − δ_COI ends near its pre-fault value + 2πk
  std::optional<double> reset_time;
  std::optional<TriggerDecision> decision;  // kLyapunov only
  std::vector<NetworkTraceRow> trace;
};

// Runs the study from its operating point (t = 0) to t_end with the converter of
// study.options. `rule` is required for NetworkTrigger::kLyapunov. Throws Error for invalid
// options (an ω target outside the PLL limiter too), a fault bus that is not a network node
// (a machine's internal node, or no node at all), or a state that blows up.
MultiMachineResult simulate_multi_machine(const NetworkStudy& study,
                                          const MultiMachineOptions& options,
                                          const TriggerRule& rule = {});

// The trace as CSV (t,U,P,Q,delta,omega,f_hz,omega_coi,delta_coi,i_d,i_q,fault,lvrt,reset).
std::string network_trace_csv(const std::vector<NetworkTraceRow>& trace);

}  // namespace lyapkit
