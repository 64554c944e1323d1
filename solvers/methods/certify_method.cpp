#include "solvers/methods/certify_method.h"

#include <fmt/format.h>

#include "lib/error.h"

namespace lyapkit {

namespace {

// Runs ATRM (its eCCT skipped) and certifies the reported expansion's V at its level k0.
CertifiedCandidate certify_atrm(const FaultScenario& scenario, AtrmOptions atrm,
                                const CertifyOptions& options) {
  options.validate("certify");
  atrm.estimate_cct = false;
  atrm.certify = false;  // proved below, with `options`
  const AtrmResult r = lyapkit::atrm(scenario, atrm);
  const AtrmExpansion& shown = r.reported();
  CertifiedCandidate out;
  out.V = shown.V;
  out.c_verified = shown.level;
  out.method = "atrm";
  out.note = fmt::format(
      "ATRM expansion N = {} at k0 = {:.6g} ({}: {})", shown.degree, shown.level,
      shown.sampled ? "sampled level check passed" : "sampled level check failed", r.message);
  out.result = certify(scenario, out.V, out.c_verified, options);
  return out;
}

}  // namespace

CertifiedCandidate certify_zubov(const FaultScenario& scenario, const ZubovLyapunovOptions& zubov,
                                 const CertifyOptions& options, const std::string& model) {
  options.validate("certify");
  if (!model.empty()) require_certify_states(scenario.dimension(), model);
  const ZubovLyapunov built = build_zubov_lyapunov(scenario, zubov, "certify");
  if (!built.level.c)
    throw Error(fmt::format("certify: V^({}) has no critical level: {}", zubov.degree,
                            built.level.message));
  CertifiedCandidate out;
  out.V = built.zu.V;
  out.c_verified = *built.level.c;
  out.method = "zubov";
  out.note = fmt::format("Zubov V^({}){}, critical level {} by the ray check ({})", zubov.degree,
                         model.empty() ? "" : " of model " + model,
                         critical_level_status_name(built.level.status), built.level.message);
  out.result = certify(scenario, out.V, out.c_verified, options);
  return out;
}

CertifiedCandidate certify_method(const FaultScenario& scenario, const std::string& method,
                                  const ZubovLyapunovOptions& zubov, const AtrmOptions& atrm,
                                  const CertifyOptions& options, const std::string& model) {
  if (method == "zubov") return certify_zubov(scenario, zubov, options, model);
  if (!model.empty())
    throw Error(fmt::format(
        "certify: model {}: method must be zubov (ATRM certificates are for the built-in GFL "
        "model), got '{}'",
        model, method));
  if (method == "atrm") return certify_atrm(scenario, atrm, options);
  throw Error(fmt::format("certify: method must be zubov or atrm, got '{}'", method));
}

}  // namespace lyapkit
