// Real critical clearing time of any FaultScenario (lib/system.h) by simulation: the n-state
// counterpart of solvers/cct.h, with the same options, result and scan + bisection contract.
// From the pre-fault SEP: the inception jump, the fault stage for t_c, the clearing jump, the
// post-fault stage; stable means settling on the post-fault SEP itself (classify_n with every
// period shift 0: a slip of a periodic state is loss of synchronism).
#pragma once

#include <Eigen/Core>

#include "lib/system.h"
#include "solvers/cct.h"

namespace lyapkit {

// The post-fault initial state after clearing at t_c (absolute states): jumps applied when
// options.switching_jumps (the scenario's jump map; none without one). Throws Error for
// invalid options (CctOptions::validate, ClassifyOptions::validate), t_c not in
// [0, kMaxClearingTime] s, a scenario without a fault stage (naming it), and a fault-on
// trajectory that becomes non-finite.
Eigen::VectorXd clearing_state_n(const FaultScenario& scenario, double t_c,
                                 const CctOptions& options = {});
// Whether clearing at t_c leads back to the post-fault SEP (same errors as clearing_state_n).
bool stable_after_clearing_n(const FaultScenario& scenario, double t_c,
                             const CctOptions& options = {});

// First instability in t_c (first_instability of solvers/cct.h on stable_after_clearing_n).
// Throws Error as clearing_state_n; a scenario without a fault stage has no CCT.
CctResult real_cct(const FaultScenario& scenario, const CctOptions& options = {});

}  // namespace lyapkit
