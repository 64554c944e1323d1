#include "solvers/methods/certify_method.h"

#include <fmt/format.h>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/poly/two_variable.h"

namespace lyapkit {

namespace {

// V's certificate on either model kind (certify() takes the scenario and a PolynomialN).
CertifyResult certify_on(const GflModel& model, const Polynomial2& V, double c,
                         const CertifyOptions& options) {
  return certify(gfl_scenario(model), graded(V), c, options);
}
CertifyResult certify_on(const ModelFile& model, const PolynomialN& V, double c,
                         const CertifyOptions& options) {
  return certify(model.scenario(), V, c, options);
}

// The candidate's V: the built-in's certificates fingerprint V in the 2-state layout.
void set_candidate_v(Polynomial2& out, const PolynomialN& V) { out = dense2(V, "certify"); }
void set_candidate_v(PolynomialN& out, const PolynomialN& V) { out = V; }

// V^(M) of `built` (build_zubov_lyapunov, either model kind) and its critical level, certified
// on `model`. `of` names the model in the candidate's note ("" for the built-in GFL).
template <class Candidate, class Model, class Built>
Candidate certified_zubov(const Model& model, Built built, int degree, const std::string& of,
                          const CertifyOptions& options) {
  if (!built.level.c)
    throw Error(
        fmt::format("certify: V^({}) has no critical level: {}", degree, built.level.message));
  Candidate out;
  set_candidate_v(out.V, built.zu.V);
  out.c_verified = *built.level.c;
  out.method = "zubov";
  out.note = fmt::format("Zubov V^({}){}, critical level {} by the ray check ({})", degree, of,
                         critical_level_status_name(built.level.status), built.level.message);
  out.result = certify_on(model, out.V, out.c_verified, options);
  return out;
}

}  // namespace

CertifiedCandidate certify_zubov(const GflModel& model, const ZubovLyapunovOptions& zubov,
                                 const CertifyOptions& options) {
  options.validate("certify");
  return certified_zubov<CertifiedCandidate>(model, build_zubov_lyapunov(model, zubov, "certify"),
                                             zubov.degree, "", options);
}

CertifiedCandidateN certify_zubov(const ModelFile& model, const ZubovLyapunovNOptions& zubov,
                                  const CertifyOptions& options) {
  options.validate("certify");
  require_certify_states(model.dimension(),
                         model.name());  // before V is built: that alone takes long for n = 4
  return certified_zubov<CertifiedCandidateN>(model, build_zubov_lyapunov(model, zubov, "certify"),
                                              zubov.degree, " of model " + model.name(), options);
}

CertifiedCandidate certify_atrm(const GflModel& model, AtrmOptions atrm,
                                const CertifyOptions& options) {
  options.validate("certify");
  atrm.estimate_cct = false;
  atrm.certify = false;  // proved below, with `options`
  const AtrmResult r = lyapkit::atrm(gfl_scenario(model), atrm);
  const AtrmExpansion& shown = r.reported();
  CertifiedCandidate out;
  out.V = dense2(shown.V, "certify");
  out.c_verified = shown.level;
  out.method = "atrm";
  out.note = fmt::format(
      "ATRM expansion N = {} at k0 = {:.6g} ({}: {})", shown.degree, shown.level,
      shown.sampled ? "sampled level check passed" : "sampled level check failed", r.message);
  out.result = certify_on(model, out.V, out.c_verified, options);
  return out;
}

CertifiedCandidate certify_method(const GflModel& model, const std::string& method,
                                  const ZubovLyapunovOptions& zubov, const AtrmOptions& atrm,
                                  const CertifyOptions& options) {
  if (method == "zubov") return certify_zubov(model, zubov, options);
  if (method == "atrm") return certify_atrm(model, atrm, options);
  throw Error(fmt::format("certify: method must be zubov or atrm, got '{}'", method));
}

CertifiedCandidateN certify_method(const ModelFile& model, const std::string& method,
                                   const ZubovLyapunovNOptions& zubov,
                                   const CertifyOptions& options) {
  if (method != "zubov")
    throw Error(fmt::format(
        "certify: model {}: method must be zubov (ATRM certificates are for the built-in GFL "
        "model), got '{}'",
        model.name(), method));
  return certify_zubov(model, zubov, options);
}

}  // namespace lyapkit
