// What `lyapkit atrm` prints (SPEC §4, §8): the ATRM run of the built-in GFL
// (solvers/methods/atrm.h) or of a model file with its assessment (solvers/methods/atrm_n.h), as
// one JSON object or as the command's lines. The run's wall time is the caller's (`seconds`).
#pragma once

#include <string>

#include "solvers/methods/atrm.h"
#include "solvers/methods/atrm_n.h"

namespace lyapkit {

// rf_ohm, v0, k0, start_level, sound_start, degrees, t_s, degree, reported, level, area, ecct,
// cct, error, ecct_message, sampled, certified, decision, conservative, expansions (each with its
// level, status, area, error and adaptive run), message, start_vdot_positive_arcs (where V0 is
// not a Lyapunov function on {V0 = k0}), coefficients ([i, j, value]) and certify.
std::string to_json(const AtrmResult& r, const AtrmOptions& options, const GflModel& model,
                    double seconds);
std::string report(const AtrmResult& r, const GflModel& model, double seconds);

// model, states, units, sep, v0, level, check_c, level_sampled, ecct, cct, error, ecct_message,
// sampled, certified, decision, certify, conservative (null without a [fault] stage), coverage,
// coverage_note, reference, expansions, message, coefficients ([alpha, value]) and the run's
// fields of the built-in's (k0, start_level, sound_start, degrees, t_s, degree, reported).
std::string to_json(const AtrmNResult& r, const AtrmNOptions& options, const AtrmAssessmentN& a,
                    const ModelFile& model, double seconds);
std::string report(const AtrmNResult& r, const AtrmAssessmentN& a, const ModelFile& model,
                   double seconds);

}  // namespace lyapkit
