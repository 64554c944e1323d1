// What `lyapkit sd` reports (SPEC §2, §8) of a stability domain (solvers/domain/domain.h): a
// traced one with its area and ω_cr, or a sampled one; each as one JSON object (to_json, the
// keys of `sd --json`) or as text (report).
#pragma once

#include <string>

#include "solvers/domain/domain.h"

namespace lyapkit {

// The boundary polylines as CSV (curve, uep_delta_rad, side, delta_rad, omega_rad_s).
std::string boundary_csv(const StabilityDomain& domain);

// One JSON object (the keys of SPEC §2 / `sd --json`); Throws Error naming a field whose
// number is not finite.
std::string to_json(const TracedDomain& d);
std::string to_json(const SampledDomain& d);
// The text of `lyapkit sd`.
std::string report(const TracedDomain& d);
std::string report(const SampledDomain& d);

}  // namespace lyapkit
