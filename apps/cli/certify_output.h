// How a certificate (solvers/certify.h, solvers/certify_n.h) is printed, by `certify` and by
// `atrm` (the proof of its region): one JSON object, or the human lines.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "solvers/certify.h"
#include "solvers/certify_n.h"

namespace lyapkit::cli {

// level, c_verified, c_sampled, certified, decision, c_certified, c_refuted, counterexample,
// c_not_decided, not_decided, box, cells, boxes, depth, failing, ...
nlohmann::json certify_json(const CertifyResult& r);
nlohmann::json certify_json(const CertifyResultN& r);
// The built-in GFL's certificate (x1 in rad, x2 in rad/s).
void print_certify(const CertifyResult& r);
// `units[d]`: the unit of state d (may be empty); `defect_line`: the line of pm_defect.
void print_certify(const CertifyResultN& r, const std::vector<std::string>& units,
                   const std::string& defect_line);
// A model file's certificate: its post-fault states' units and its SEP defect.
void print_certify(const CertifyResultN& r, const ModelFile& model);

}  // namespace lyapkit::cli
