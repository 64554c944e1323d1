// Estimated critical clearing time of any FaultScenario for a polynomial Lyapunov function and
// level (the n-state counterpart of solvers/ecct.h, same definition, paper §IV "Estimated CCT"):
// along the fault-on trajectory, with the jumps at inception and clearing, eCCT is the first
// fault duration t at which the post-clearing state leaves {V ≤ c}; compared with the real CCT
// of solvers/scenario_cct.h (error = (real − estimated)/real, conservative = eCCT ≤ real CCT).
#pragma once

#include <optional>

#include "lib/polynomial_n.h"
#include "lib/system.h"
#include "solvers/ecct.h"

namespace lyapkit {

// First fault duration t ≤ options.t_max with V(x⁺(t) − x_s) = c, x⁺(t) the post-clearing state
// (clearing jump applied when options.cct.switching_jumps) and x_s the post-fault SEP; 0 when
// the state at inception is already outside; empty when V < c up to t_max. Throws Error for V of
// another dimension, c not finite, options invalid (t_max not in (0, kMaxClearingTime] s,
// OdeOptions, CctOptions, ClassifyOptions), a scenario without a fault stage (naming it), and a
// fault-on trajectory that becomes non-finite before leaving {V ≤ c}.
std::optional<double> estimated_cct(const FaultScenario& scenario, const PolynomialN& V, double c,
                                    const EcctOptions& options = {});

// estimated_cct and real_cct (solvers/scenario_cct.h) side by side.
EcctResult ecct(const FaultScenario& scenario, const PolynomialN& V, double c,
                const EcctOptions& options = {});

}  // namespace lyapkit
