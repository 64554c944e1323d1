// A certificate's lines (solvers/certify/certify.h), as `lyapkit certify` prints them: the
// level, the decision and the boxes that failed, the certified, not-decided and refuted levels,
// the cell grid, the box counts, the local region, the SEP's defect and the eCCT. Its JSON is
// to_json (certify.h).
#pragma once

#include <string>

#include "solvers/certify/certify.h"

namespace lyapkit {

// The certificate of V on `scenario` (certify()): in its post-fault states' units, with the
// defect of the prover that ran (the built-in GFL's P_m defect, a model file's |F(SEP)|).
std::string report(const CertifyResult& r, const FaultScenario& scenario);

}  // namespace lyapkit
