// The Lyapunov trigger of the PLL-reset control (paper Fig. 6, SPEC §5): the Zubov region of
// the post-fault (post-LVRT) stage, built by solvers/methods/zubov_lyapunov.h like `lyapkit zubov`
// and `codegen --method zubov`, and decided as the generated header's NAME_is_inside decides: the
// certified region (solvers/certify/certify.h) by default, so that "no reset" is said only of
// states proved to settle on the SEP (SPEC §7).
#pragma once

#include <string>

#include "lib/lyapunov_region.h"
#include "lib/system.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/certify/certify.h"
#include "solvers/emit/evaluator_codegen.h"
#include "solvers/methods/zubov_lyapunov.h"

namespace lyapkit {

// Which region the trigger decides with.
enum class TriggerRegion {
  kCertified,  // the interval proof's region; without a certified level every state is outside
  kSampled,    // the sampled segment test (LyapunovRegion), on explicit request only: not proved
};

struct ResetTrigger {
  // V^(M), its sampled level c, δ_s, the wrap; spec.certified: the proved region (kCertified).
  EvaluatorSpec spec;
  std::vector<double> phi;  // V's quadratic φ (ZubovLyapunov::phi)
  TriggerRegion region = TriggerRegion::kCertified;
  bool level_verified = false;  // c passed its sampled check on rays
  std::string level_message;
  std::string certificate_message;  // the proof's summary, or why there is none

  bool certified() const { return spec.certified.has_value(); }
  // The level of the decision: the certified level (empty without one), or c when kSampled.
  std::optional<double> level() const;
  double value(double delta, double omega) const;  // V at absolute PLL coordinates
  // The decision (the header's NAME_is_inside, or NAME_is_inside_sampled when kSampled).
  bool inside(double delta, double omega) const;
  // The sampled segment test, reported beside the decision (never decides with kCertified).
  bool inside_sampled(double delta, double omega) const;
  // Outside the decision's region: judged unstable, a reset fires (Fig. 6).
  bool fires(double delta, double omega) const { return !inside(delta, omega); }
};

// The trigger of a Zubov function built for the GFL scenario (gfl_scenario; its c passed or
// failed its sampled check): with kCertified, certify() proves the region at c with its level
// search (its eCCT skipped); a failed proof leaves certified() false and the reason in
// certificate_message. Throws Error if V has no finite critical level, and as certify() for bad
// options.
ResetTrigger make_reset_trigger(const FaultScenario& scenario, const ZubovLyapunov& zubov,
                                TriggerRegion region = TriggerRegion::kCertified,
                                CertifyOptions certify_options = decision_certify_options(2));

}  // namespace lyapkit
