// What `lyapkit zubov --model` and Python's zubov(model=) print for a model file's V^(M) (SPEC §8):
// the assessment's fields (solvers/methods/zubov_assessment.h) with the model's states, V's terms
// and the options it was built with; as one JSON object or as the command's lines.
#pragma once

#include <string>

#include "solvers/methods/zubov_assessment.h"

namespace lyapkit {

// The fields of to_json(a, model, build.level) and model, states, units, sep, degree, phi, form
// ("v", "w"), arithmetic ("exact", "double"), zubov_status and coefficients ([alpha, value]).
std::string to_json(const ZubovLyapunovN& build, const ZubovLyapunovNOptions& options,
                    const ZubovAssessmentFile& a, const ModelFile& model);

// The same as the lines of `lyapkit zubov --model` (ending with the run's `seconds`).
std::string report(const ZubovLyapunovN& build, const ZubovLyapunovNOptions& options,
                   const ZubovAssessmentFile& a, const ModelFile& model, double seconds);

}  // namespace lyapkit
