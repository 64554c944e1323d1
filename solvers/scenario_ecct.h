// Estimated critical clearing time of any FaultScenario for a region of a polynomial Lyapunov
// function (the n-state counterpart of solvers/ecct.h, paper §IV "Estimated CCT"): along the
// fault-on trajectory, with the jumps at inception and clearing, eCCT is the first fault
// duration t at which the post-clearing state is not inside the region — the decision of the
// generated header's NAME_is_inside (SPEC §7), not a V = c crossing: a clearing jump can land
// the state in a far valley of V below c, outside the region; compared with the real CCT of
// solvers/scenario_cct.h (error = (real − estimated)/real, conservative = eCCT ≤ real CCT).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>

#include "lib/lyapunov_region.h"
#include "lib/polynomial_n.h"
#include "lib/system.h"
#include "solvers/ecct.h"

namespace lyapkit {

// The region an eCCT is of: the decision on absolute states, and its name for messages.
struct EcctRegionN {
  std::function<bool(const Eigen::VectorXd& x)> contains;
  std::string name;  // e.g. "the sampled region {V <= 0.72} of the segment test"
};

// The sampled region of V at c (LyapunovRegionN::contains with the post-fault stage's periods
// and the level search's radius: the decision of NAME_is_inside_sampled). Throws Error for V of
// another dimension or c not finite.
EcctRegionN sampled_ecct_region(const FaultScenario& scenario, const PolynomialN& V, double c,
                                double radius = kLevelRadius);

// First fault duration t ≤ options.t_max at which the post-clearing state x⁺(t) (clearing jump
// applied when options.cct.switching_jumps) is not in `region`: the states after every accepted
// step of the fault-on trajectory (steps ≤ options.ode.max_step) are tested, and the first
// interval from a state inside to one outside is bisected (by integrating from its start) to
// options.ode.event_tol; the end outside is returned. 0 when x⁺ at inception is already
// outside; empty when every tested x⁺ up to t_max is inside. Throws Error for a region without
// a test, options invalid (t_max not in (0, kMaxClearingTime] s, OdeOptions, CctOptions,
// ClassifyOptions), a scenario without a fault stage (naming it), and a fault-on trajectory that
// becomes non-finite before x⁺ leaves the region.
std::optional<double> estimated_cct(const FaultScenario& scenario, const EcctRegionN& region,
                                    const EcctOptions& options = {});

// estimated_cct and real_cct (solvers/scenario_cct.h) side by side; without an eCCT the message
// says that the post-clearing state stays in the region (named) up to t_max.
EcctResult ecct(const FaultScenario& scenario, const EcctRegionN& region,
                const EcctOptions& options = {});

}  // namespace lyapkit
