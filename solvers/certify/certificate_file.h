// A proof stored for reuse (issue 21): `certify ... --out cert.json` writes what the certified
// evaluator needs (solvers/certify/certified_evaluator.h: the certified level, the grid and cells
// of B, and the proof's summary for the banner) with fingerprints of V and of the dynamics it was
// proved for; `codegen --certificate cert.json` reads it back instead of proving again, after
// checking that both fingerprints are those of the V it builds and of its model. A proof holds
// for exactly that V (every coefficient, bit for bit) and those true dynamics, whatever the
// prover's budget was.
#pragma once

#include <string>

#include "lib/gfl/model.h"
#include "lib/poly/polynomial.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/certify/certify.h"
#include "symbolic/model/model_file.h"

namespace lyapkit {

inline constexpr const char* kCertificateFormat = "lyapkit-certificate";
inline constexpr int kCertificateVersion = 1;

// 64-bit FNV-1a of a canonical text, as "fnv1a64:" and 16 hex digits: V's terms (exponents and
// the coefficient's exact bits); the dynamics: the built-in model's every parameter (exact
// bits), or a model file's text (read again from model.source()) and its post-fault stage's
// parameter values (exact bits, overrides applied). The model file's fingerprint throws Error
// when its file cannot be read. The built-in's certificates fingerprint its V in the 2-state
// layout (gfl_fingerprint: the terms of dense2(V), lib/poly/two_variable_internal.h); a model
// file's V as it is (fingerprint).
std::string gfl_fingerprint(const Polynomial& V);
std::string fingerprint(const Polynomial& V);
std::string fingerprint(const GflModel& model);
std::string fingerprint(const ModelFile& model);

struct StoredCertificate {
  std::string subject;  // what was proved, for messages ("zubov V^(16) of gfl", ...)
  std::string v_fingerprint, dynamics_fingerprint;
  // c_certified, best.cells (B), best.boxes, best.depth and proofs: all that
  // add_certified_region uses; certified and decision set, the rest empty.
  CertifyResult result;
};

// The certificate file (JSON) of a certified result r for V and the dynamics' fingerprint,
// written atomically (lib/atomic_file.h). Throws Error("WHAT: ...") when r has no certified
// level (nothing to store) and when the file cannot be written (naming it).
void write_certificate(const std::string& path, const std::string& subject, const CertifyResult& r,
                       const std::string& v_fingerprint, const std::string& dynamics_fingerprint,
                       const std::string& what);

// Reads and validates a certificate file: JSON of format kCertificateFormat and version
// kCertificateVersion; subject and fingerprints strings; c_certified finite and > 0; proofs,
// boxes, depth integers in [0, INT_MAX]; grid.min, grid.h, grid.n of one length (the states, 1..3),
// h finite > 0, n ≥ 1; cells a string of '0'/'1' of length ∏ n with at least one '1'. Throws
// Error("WHAT PATH: ...") naming the field for anything else, and when the file cannot be read.
StoredCertificate read_certificate(const std::string& path, const std::string& what);

// Requires `stored` (read from `path`) to be made for spec.V and the model's dynamics (its
// fingerprints equal theirs) and adds its region to the spec (add_certified_region) instead of
// proving again; returns its certificate. Throws Error("codegen --certificate PATH: ...") naming
// which fingerprint differs and what was stored.
CertifyResult add_stored_region(const GflModel& model, EvaluatorSpec& spec,
                                const StoredCertificate& stored, const std::string& path);
CertifyResult add_stored_region(const ModelFile& model, EvaluatorSpec& spec,
                                const StoredCertificate& stored, const std::string& path);

}  // namespace lyapkit
