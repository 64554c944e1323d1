// `certify --method zubov|atrm`: the method's Lyapunov candidate V and its verified level, as
// `zubov` and `atrm` build them, handed to certify() (solvers/certify/certify.h).
#pragma once

#include <string>

#include "lib/poly/polynomial.h"
#include "solvers/certify/certify.h"
#include "solvers/methods/atrm.h"
#include "solvers/methods/zubov_lyapunov.h"

namespace lyapkit {

// The candidate of either model kind and its certificate.
struct CertifiedCandidate {
  Polynomial V;           // x = state − post-fault SEP
  double c_verified = 0;  // Zubov: the critical level; ATRM: the reported expansion's k0
  std::string method;     // "zubov" or "atrm"
  std::string note;       // how V was built and whether its level check passed
  CertifyResult result;
};

// Builds V^(M) of the scenario (build_zubov_lyapunov) and certifies it with its true dynamics.
// `model` names a model file in the note and the messages (empty: the built-in GFL). Throws
// Error("certify: ...") for bad options, as require_certify_states (before V is built: that
// alone takes long for n = 4) and when V has no finite critical level.
CertifiedCandidate certify_zubov(const FaultScenario& scenario, const ZubovLyapunovOptions& zubov,
                                 const CertifyOptions& options, const std::string& model = {});

// `certify` by method name, as the CLI and Python take it: "zubov" (certify_zubov with `zubov`)
// or, for the built-in GFL (empty `model`), "atrm": ATRM (its eCCT skipped) with `atrm`, the
// reported expansion's V certified at its level k0. Throws Error("certify: method must be zubov
// or atrm, got 'X'"), or for a model file Error("certify: model NAME: method must be zubov ...,
// got 'X'"), before anything is computed.
CertifiedCandidate certify_method(const FaultScenario& scenario, const std::string& method,
                                  const ZubovLyapunovOptions& zubov, const AtrmOptions& atrm,
                                  const CertifyOptions& options, const std::string& model = {});

}  // namespace lyapkit
