// Real critical clearing time by simulation (SPEC §3): from the pre-fault SEP, the inception
// jump, fault-on dynamics for t_c, the clearing jump, post-fault dynamics; stable means the
// post-fault trajectory settles on the original SEP (a 2π slip is LOS).
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "lib/model.h"
#include "solvers/classify.h"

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
  bool switching_jumps = true;  // apply the ω jumps at inception and clearing (SPEC §1)
  ClassifyOptions classify;

  // Throws Error("cct: FIELD must be ..., got X") unless t_max is in (0, kMaxClearingTime] s,
  // scan_step in [t_max / kMaxCctScanSteps, t_max] s and tolerance in
  // [kMinCctTolerance, kMaxCctTolerance] s, and classify is valid (ClassifyOptions::validate).
  void validate() const;
};

// Fault-on state at t (absolute δ, ω) starting from the pre-fault SEP.
Vec2 fault_on_state(const GflModel& model, double t, const CctOptions& options = {});
// Post-fault initial state after clearing at t_c (clearing jump applied when enabled).
Vec2 clearing_state(const GflModel& model, double t_c, const CctOptions& options = {});
// Whether clearing at t_c keeps the converter on its original SEP.
bool stable_after_clearing(const GflModel& model, double t_c, const CctOptions& options = {});

struct CctResult {
  std::optional<double> cct;  // s; empty when every t_c ≤ t_max is stable
  double stable_tc = 0;       // s, largest clearing time proved stable
  double unstable_tc = 0;     // s, smallest clearing time proved unstable (cct bracket)
  int simulations = 0;
  std::string message;
};

// First instability in t_c: forward scan, then bisection to options.tolerance. Validates the
// options first.
CctResult real_cct(const GflModel& model, const CctOptions& options = {});

// The search of real_cct for any test `stable(t_c)`: scan t_c = scan_step, 2 scan_step, ... ≤
// t_max to the first unstable clearing time (so a later window of stability is never taken for
// the CCT), then bisect [last stable, first unstable] to options.tolerance. Validates the
// options first.
CctResult first_instability(const std::function<bool(double)>& stable, const CctOptions& options);

}  // namespace lyapkit
