#include "solvers/certify_method.h"

#include <fmt/format.h>

#include "lib/error.h"

namespace lyapkit {

CertifiedCandidate certify_zubov(const GflModel& model, const ZubovLyapunovOptions& zubov,
                                 const CertifyOptions& options) {
  options.validate();
  ZubovLyapunov built = build_zubov_lyapunov(model, zubov, "certify");
  if (!built.level.c)
    throw Error(fmt::format("certify: V^({}) has no critical level: {}", zubov.degree,
                            built.level.message));
  CertifiedCandidate out;
  out.V = std::move(built.zu.V);
  out.c_verified = *built.level.c;
  out.method = "zubov";
  out.note = fmt::format("Zubov V^({}), critical level {} by the ray check ({})", zubov.degree,
                         critical_level_status_name(built.level.status), built.level.message);
  out.result = certify(model, out.V, out.c_verified, options);
  return out;
}

CertifiedCandidateN certify_zubov(const ModelFile& model, const ZubovLyapunovNOptions& zubov,
                                  const CertifyOptions& options) {
  options.validate();
  require_certify_states(model);  // before V is built: that alone takes long for n = 4
  ZubovLyapunovN built = build_zubov_lyapunov(model, zubov, "certify");
  if (!built.level.c)
    throw Error(fmt::format("certify: V^({}) has no critical level: {}", zubov.degree,
                            built.level.message));
  CertifiedCandidateN out;
  out.V = std::move(built.zu.V);
  out.c_verified = *built.level.c;
  out.method = "zubov";
  out.note = fmt::format("Zubov V^({}) of model {}, critical level {} by the ray check ({})",
                         zubov.degree, model.name(), critical_level_status_name(built.level.status),
                         built.level.message);
  out.result = certify(model, out.V, out.c_verified, options);
  return out;
}

CertifiedCandidate certify_atrm(const GflModel& model, AtrmOptions atrm,
                                const CertifyOptions& options) {
  options.validate();
  atrm.estimate_cct = false;
  const AtrmResult r = lyapkit::atrm(model, atrm);
  const AtrmExpansion& shown = r.reported();
  CertifiedCandidate out;
  out.V = shown.V;
  out.c_verified = shown.level;
  out.method = "atrm";
  out.note = fmt::format("ATRM expansion N = {} at k0 = {:.6g} ({}: {})", shown.degree, shown.level,
                         shown.certified ? "ray check passed" : "ray check failed", r.message);
  out.result = certify(model, out.V, out.c_verified, options);
  return out;
}

}  // namespace lyapkit
