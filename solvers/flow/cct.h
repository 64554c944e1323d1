// Real critical clearing time of any FaultScenario (lib/system.h) by simulation (SPEC §3): from
// the pre-fault SEP, the inception jump, the fault stage for t_c, the clearing jump, the
// post-fault stage; stable means settling on the post-fault SEP itself (classify with every
// period shift 0: a slip of a periodic state, the GFL's 2π, is loss of synchronism).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>

#include "lib/system.h"
#include "solvers/flow/classify.h"

namespace lyapkit {

inline constexpr double kMaxClearingTime = 100.0;  // s, longest t_max accepted
// Work budget of real_cct: at most this many scan simulations (t_max / scan_step), each a
// few ms, so that no accepted options run for minutes.
inline constexpr int kMaxCctScanSteps = 5000;
inline constexpr double kMinCctTolerance = 1e-9, kMaxCctTolerance = 0.1;  // s

struct CctOptions {
  double t_max = 2.0;           // s, longest clearing time searched
  double scan_step = 0.02;      // s, forward scan that finds the first unstable clearing time
  double tolerance = 1e-5;      // s, width of the final bisection bracket
  bool switching_jumps = true;  // apply the jumps at inception and clearing (SPEC §1)
  ClassifyOptions classify;

  // Throws Error("cct: FIELD must be ..., got X") unless t_max is in (0, kMaxClearingTime] s,
  // scan_step in [t_max / kMaxCctScanSteps, t_max] s and tolerance in
  // [kMinCctTolerance, kMaxCctTolerance] s, and classify is valid (ClassifyOptions::validate).
  void validate(const char* where) const;
};

struct CctResult {
  std::optional<double> cct;  // s; empty when every t_c ≤ t_max is stable
  double stable_tc = 0;       // s, largest clearing time proved stable
  double unstable_tc = 0;     // s, smallest clearing time proved unstable (cct bracket)
  int simulations = 0;
  std::string message;
  bool switching_jumps = false;  // real_cct: the jumps were applied (option and a jump map)
  double seconds = 0;            // real_cct: wall time

  // The JSON object of one CCT (SPEC §3): cct (null when none), bracket [stable_tc,
  // unstable_tc or null], switching_jumps, simulations, message, seconds.
  std::string to_json() const;
  // "CCT = … s, bracket […] s, N simulations" or "no CCT: MESSAGE (N simulations)", one line.
  std::string report() const;
};

// The fault-on state at t (absolute states) from the pre-fault SEP (inception jump applied
// when options.switching_jumps), and the post-fault initial state after clearing at t_c
// (clearing jump applied too). Throws Error for invalid options (CctOptions::validate), t not
// in [0, kMaxClearingTime] s, a scenario without a fault stage (naming it), and a fault-on
// trajectory that becomes non-finite.
Eigen::VectorXd fault_on_state(const FaultScenario& scenario, double t,
                               const CctOptions& options = {});
Eigen::VectorXd clearing_state(const FaultScenario& scenario, double t_c,
                               const CctOptions& options = {});
// Whether clearing at t_c leads back to the post-fault SEP (same errors as clearing_state).
bool stable_after_clearing(const FaultScenario& scenario, double t_c,
                           const CctOptions& options = {});

// First instability in t_c (first_instability on stable_after_clearing). Throws Error as
// clearing_state; a scenario without a fault stage has no CCT.
CctResult real_cct(const FaultScenario& scenario, const CctOptions& options = {});

// The search of real_cct for any test `stable(t_c)`: scan t_c = scan_step, 2 scan_step, ... ≤
// t_max to the first unstable clearing time (so a later window of stability is never taken for
// the CCT), then bisect [last stable, first unstable] to options.tolerance. Validates the
// options first.
CctResult first_instability(const std::function<bool(double)>& stable, const CctOptions& options);

}  // namespace lyapkit
