// `--trigger lyapunov` of the multi-machine study: at clearing, the Thevenin equivalent seen
// from the converter bus becomes a single-machine model (solvers/network/thevenin.h), whose
// Zubov region is built by the same pipeline as `lyapkit zubov` and `simulate`
// (solvers/gfl/reset_trigger.h); the reset fires only when the PLL state is outside it.
#pragma once

#include "solvers/methods/zubov_lyapunov.h"
#include "solvers/network/multi_machine.h"

namespace lyapkit {

// The rule for simulate_multi_machine; `study` must outlive it. Throws Error at once for a
// Zubov degree outside 2..40, fewer than 8 rays or a φ that is not positive definite. A
// Thevenin equivalent without an equilibrium (|P_m| ≥ P_e) is judged unstable: the reset fires.
TriggerRule make_thevenin_zubov_rule(const NetworkStudy& study, const ZubovLyapunovOptions& zubov);

}  // namespace lyapkit
