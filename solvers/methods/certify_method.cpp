#include "solvers/methods/certify_method.h"

#include <fmt/format.h>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"

namespace lyapkit {

namespace {

// V^(M) of `built` (build_zubov_lyapunov) and its critical level, not yet
// certified. `of` names the model in the candidate's note ("" for the built-in GFL).
CertifiedCandidate zubov_candidate(const ZubovLyapunov& built, int degree, const std::string& of) {
  if (!built.level.c)
    throw Error(
        fmt::format("certify: V^({}) has no critical level: {}", degree, built.level.message));
  CertifiedCandidate out;
  out.V = built.zu.V;
  out.c_verified = *built.level.c;
  out.method = "zubov";
  out.note = fmt::format("Zubov V^({}){}, critical level {} by the ray check ({})", degree, of,
                         critical_level_status_name(built.level.status), built.level.message);
  return out;
}

}  // namespace

CertifiedCandidate certify_zubov(const GflModel& model, const ZubovLyapunovOptions& zubov,
                                 const CertifyOptions& options) {
  options.validate("certify");
  CertifiedCandidate out = zubov_candidate(
      build_zubov_lyapunov(gfl_scenario(model), zubov, "certify"), zubov.degree, "");
  out.result = certify(gfl_scenario(model), out.V, out.c_verified, options);
  return out;
}

CertifiedCandidate certify_zubov(const ModelFile& model, const ZubovLyapunovOptions& zubov,
                                 const CertifyOptions& options) {
  options.validate("certify");
  require_certify_states(model.dimension(),
                         model.name());  // before V is built: that alone takes long for n = 4
  CertifiedCandidate out = zubov_candidate(build_zubov_lyapunov(model.scenario(), zubov, "certify"),
                                           zubov.degree, " of model " + model.name());
  out.result = certify(model.scenario(), out.V, out.c_verified, options);
  return out;
}

CertifiedCandidate certify_atrm(const GflModel& model, AtrmOptions atrm,
                                const CertifyOptions& options) {
  options.validate("certify");
  atrm.estimate_cct = false;
  atrm.certify = false;  // proved below, with `options`
  const AtrmResult r = lyapkit::atrm(gfl_scenario(model), atrm);
  const AtrmExpansion& shown = r.reported();
  CertifiedCandidate out;
  out.V = shown.V;
  out.c_verified = shown.level;
  out.method = "atrm";
  out.note = fmt::format(
      "ATRM expansion N = {} at k0 = {:.6g} ({}: {})", shown.degree, shown.level,
      shown.sampled ? "sampled level check passed" : "sampled level check failed", r.message);
  out.result = certify(gfl_scenario(model), out.V, out.c_verified, options);
  return out;
}

CertifiedCandidate certify_method(const GflModel& model, const std::string& method,
                                  const ZubovLyapunovOptions& zubov, const AtrmOptions& atrm,
                                  const CertifyOptions& options) {
  if (method == "zubov") return certify_zubov(model, zubov, options);
  if (method == "atrm") return certify_atrm(model, atrm, options);
  throw Error(fmt::format("certify: method must be zubov or atrm, got '{}'", method));
}

CertifiedCandidate certify_method(const ModelFile& model, const std::string& method,
                                  const ZubovLyapunovOptions& zubov,
                                  const CertifyOptions& options) {
  if (method != "zubov")
    throw Error(fmt::format(
        "certify: model {}: method must be zubov (ATRM certificates are for the built-in GFL "
        "model), got '{}'",
        model.name(), method));
  return certify_zubov(model, zubov, options);
}

}  // namespace lyapkit
