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
  Polynomial V;          // x = state − post-fault SEP
  double c_verified = 0;  // Zubov: the critical level; ATRM: the reported expansion's k0
  std::string method;     // "zubov" or "atrm"
  std::string note;       // how V was built and whether its level check passed
  CertifyResult result;
};

// Builds V^(M) (build_zubov_lyapunov) and certifies it. Throws Error("certify: ...") for bad
// options and when V has no finite critical level.
CertifiedCandidate certify_zubov(const GflModel& model, const ZubovLyapunovOptions& zubov,
                                 const CertifyOptions& options);

// The same for a model file (n ≤ kMaxCertifyStates states): V^(M) of build_zubov_lyapunov
// (zubov_lyapunov.h) and its certificate with the model's true dynamics. Throws Error as
// certify (certify.h), and when V has no finite critical level.
CertifiedCandidate certify_zubov(const ModelFile& model, const ZubovLyapunovOptions& zubov,
                                 const CertifyOptions& options);

// Runs ATRM (its eCCT skipped) and certifies the reported expansion's V at its level k0.
CertifiedCandidate certify_atrm(const GflModel& model, AtrmOptions atrm,
                                const CertifyOptions& options);

// `certify` by method name, as the CLI and Python take it: "zubov" (certify_zubov with `zubov`)
// or "atrm" (certify_atrm with `atrm`). Throws Error("certify: method must be zubov or atrm,
// got 'X'") before anything is computed.
CertifiedCandidate certify_method(const GflModel& model, const std::string& method,
                                  const ZubovLyapunovOptions& zubov, const AtrmOptions& atrm,
                                  const CertifyOptions& options);
// The same for a model file, where the method is "zubov" only (ATRM's candidate is the built-in
// GFL model's). Throws Error("certify: model NAME: method must be zubov ..., got 'X'").
CertifiedCandidate certify_method(const ModelFile& model, const std::string& method,
                                  const ZubovLyapunovOptions& zubov, const CertifyOptions& options);

}  // namespace lyapkit
