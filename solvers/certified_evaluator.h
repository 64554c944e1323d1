// The certified region of an evaluator header (symbolic/evaluator_codegen.h, issue 11): V's
// certificate (solvers/certify.h, certify_n.h) at the header's level turned into
// NAME_is_inside_certified, NAME_certified_* and the banner's summary of the proof, for the
// built-in GFL model and for 2-state model files (SPEC §8) by one conversion.
#pragma once

#include "lib/model.h"
#include "solvers/certify.h"
#include "solvers/certify_n.h"
#include "symbolic/evaluator_codegen.h"
#include "symbolic/model_file.h"

namespace lyapkit {

// A 2-state header spec with its certified region, and the certificate it came from.
struct CertifiedEvaluator {
  EvaluatorSpec spec;          // spec.certified set; banner rows "certified level", "certificate"
  CertifyResultN certificate;  // the 2-state built-in's in the n-state types (as_n)
};

// Adds r's region {x ∈ B : V ≤ c_certified} to the 2-state spec: spec.certified (B's grid and
// cells, c_certified) and the banner rows naming the level, B's cells with their size in the
// states' units, the boxes, depth, arithmetic and level proofs. Throws Error("codegen: no certified
// region for the header: MESSAGE") when r has no certified level, and Error for a certificate that
// is not of 2 states.
void add_certified_region(EvaluatorSpec& spec, const CertifyResultN& r);

// Certifies spec.V at spec.level (the verified critical level, or ATRM's k0) with the built-in
// model's true dynamics (certify(); its eCCT skipped, options.estimate_cct ignored) and adds the
// region. Throws Error as certify() and add_certified_region.
CertifiedEvaluator certified_evaluator(const GflModel& model, EvaluatorSpec spec,
                                       CertifyOptions options = {});

// Throws Error("codegen: a certified header covers 2-state models; model NAME has N states")
// unless the model has 2 states (call it before V is built: that alone takes long for n = 4).
void require_certified_header_states(const ModelFile& model);

// The same for a model file's spec (zubov_evaluator_spec): the certificate of spec.V with the
// model's true dynamics (certify_n.h), added to spec.two_state(). Throws Error as
// require_certified_header_states, two_state(), certify() and add_certified_region.
CertifiedEvaluator certified_evaluator(const ModelFile& model, const EvaluatorSpecN& spec,
                                       CertifyOptions options = {});

}  // namespace lyapkit
