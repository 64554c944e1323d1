// The verdicts on a Zubov estimate (V, c) in any dimension (SPEC §4): sampled words only; the
// interval prover's are solvers/certify/certify_options.h's.
#pragma once

#include <optional>
#include <string>

namespace lyapkit {

// The verdicts on a Zubov estimate (V, c), the same for every model: `verified` when the
// critical level exists and passed its check on the denser ray set; `conservative` when it is
// verified and its estimated CCT is at most the real CCT (SPEC §4, "Estimated CCT").
struct ZubovVerdict {
  bool verified = false;
  bool conservative = false;
};
// `ecct_conservative`: EcctResult::conservative (false when the model has no fault).
ZubovVerdict zubov_verdict(const std::optional<double>& c, bool level_verified,
                           bool ecct_conservative);

// The level a header's certificate is proved at (and the sampled header's level): c when it
// passed its sampled check on rays; else throws Error("codegen: the critical level of WHAT
// failed its sampled check ...: LEVEL_MESSAGE").
double verified_level(const std::optional<double>& c, bool level_verified, const std::string& what,
                      const std::string& level_message);

}  // namespace lyapkit
