// The certified region of an evaluator header (solvers/emit/evaluator_codegen.h, issue 11): V's
// certificate (solvers/certify/certify.h) at the header's level turned into
// NAME_is_inside_certified, NAME_certified_* and the banner's summary of the proof, for the
// built-in GFL model and for model files (SPEC §8) of up to kMaxCertifyStates states by one
// conversion.
#pragma once

#include "lib/gfl/model.h"
#include "solvers/certify/certify.h"
#include "solvers/emit/evaluator_codegen.h"
#include "symbolic/model/model_file.h"

namespace lyapkit {

// The proof options of a default decision (the header of `codegen`, the trigger of `simulate`,
// the certified figures of `zubov`): certify()'s, with at most kDecisionBoxes boxes per proof for
// 2 states (the paper's M = 16 takes about 2·10⁴; near a saddle-node the proof would run for
// minutes: over the budget the level is not certified, "not decided") and certify()'s own budget
// for 3 (gfl_pll_lpf takes 4·10⁵).
inline constexpr long kDecisionBoxes = 100000;
CertifyOptions decision_certify_options(int states);

// Adds r's region {x ∈ B : V ≤ c_certified} to the spec: spec.certified (B's grid and cells,
// c_certified) and the banner rows "certified level" and "certificate" (B's cells with their
// size in the states' units, the boxes, depth, arithmetic and level proofs). Throws
// Error("codegen: no certified region for the header: MESSAGE") when r has no certified level,
// and Error when r's states are not the spec's.
void add_certified_region(EvaluatorSpec& spec, const CertifyResult& r);

// Certifies spec.V at spec.level (the verified critical level, or ATRM's k0) with the model's
// true dynamics (certify() with decision_certify_options(the model's states): its level search,
// its eCCT skipped), adds the region and returns the certificate. Throws Error as certify() and
// add_certified_region; for a model file's spec (zubov_evaluator_spec) also as
// require_certify_states (call that before V is built: for 4 states that alone takes long).
CertifyResult certify_evaluator(const GflModel& model, EvaluatorSpec& spec);
CertifyResult certify_evaluator(const ModelFile& model, EvaluatorSpec& spec);

}  // namespace lyapkit
