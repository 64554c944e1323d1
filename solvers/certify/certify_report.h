// A certificate's lines (solvers/certify/certify.h, solvers/certify/certify_n.h), as `lyapkit
// certify` prints them: the level, the decision and the boxes that failed, the certified,
// not-decided and refuted levels, the cell grid, the box counts, the local region, the SEP's defect
// and the eCCT. Its JSON is to_json (certify_n.h).
#pragma once

#include <string>

#include "solvers/certify/certify.h"
#include "solvers/certify/certify_n.h"

namespace lyapkit {

// The built-in GFL's certificate (x1 in rad, x2 in rad/s).
std::string report(const CertifyResult& r);
// A model file's certificate: its post-fault states' units and its SEP defect.
std::string report(const CertifyResultN& r, const ModelFile& model);

}  // namespace lyapkit
