// How a certificate (solvers/certify.h) is printed, by `certify` and by `zubov --certify` and
// `atrm --certify`: one JSON object, or the human lines.
#pragma once

#include <nlohmann/json.hpp>

#include "solvers/certify.h"

namespace lyapkit::cli {

// level, c_verified, certified, c_certified, c_refuted, box, cells, boxes, depth, failing, ...
nlohmann::json certify_json(const CertifyResult& r);
void print_certify(const CertifyResult& r);

}  // namespace lyapkit::cli
