// The Lyapunov trigger of the PLL-reset control (paper Fig. 6, SPEC §5): the Zubov region of
// the post-fault (post-LVRT) stage, built by solvers/zubov_lyapunov.h like `lyapkit zubov` and
// `codegen --method zubov`, so all three agree exactly.
#pragma once

#include <string>

#include "lib/lyapunov_region.h"
#include "lib/model.h"
#include "solvers/zubov_lyapunov.h"

namespace lyapkit {

struct ResetTrigger {
  LyapunovRegion region;  // V^(M), c, δ_s; wrapped as the generated evaluator (SPEC §7)
  bool level_verified = false;
  std::string level_message;

  double value(double delta, double omega) const { return region.value(delta, omega); }
  // Outside the estimated stability domain: judged unstable, a reset fires (Fig. 6).
  bool fires(double delta, double omega) const { return !region.contains(delta, omega); }
};

// The trigger from a built Zubov function. Throws Error if it has no finite critical level.
ResetTrigger make_reset_trigger(const ZubovLyapunov& zubov, double sep_delta);

// Builds the Zubov function of `model` (build_zubov_lyapunov) and its trigger.
ResetTrigger make_zubov_trigger(const GflModel& model, const ZubovLyapunovOptions& options = {});

}  // namespace lyapkit
