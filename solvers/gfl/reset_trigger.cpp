#include "solvers/gfl/reset_trigger.h"

#include <fmt/format.h>

#include "lib/error.h"
#include "solvers/certify/certified_evaluator.h"

namespace lyapkit {

std::optional<double> ResetTrigger::level() const {
  if (region == TriggerRegion::kSampled) return spec.level;
  if (spec.certified) return spec.certified->level;
  return std::nullopt;
}

double ResetTrigger::value(double delta, double omega) const {
  return evaluator_region(spec).value(Eigen::Vector2d(delta, omega));
}

bool ResetTrigger::inside(double delta, double omega) const {
  if (region == TriggerRegion::kCertified && !spec.certified) return false;
  return evaluator_is_inside(spec, CodegenPrecision::kDouble, Eigen::Vector2d(delta, omega));
}

bool ResetTrigger::inside_sampled(double delta, double omega) const {
  return evaluator_region(spec).contains(Eigen::Vector2d(delta, omega));
}

ResetTrigger make_reset_trigger(const FaultScenario& scenario, const ZubovLyapunov& zubov,
                                TriggerRegion region, CertifyOptions certify_options) {
  if (!zubov.level.c)
    throw Error("simulate: the Zubov V has no finite critical level: " + zubov.level.message);
  ResetTrigger trigger;
  trigger.spec =
      gfl_evaluator_spec(zubov.zu.V, *zubov.level.c, scenario.post_fault_equilibrium()[0]);
  trigger.phi = zubov.phi;
  trigger.region = region;
  trigger.level_verified = zubov.level.verified;
  trigger.level_message = zubov.level.message;
  if (region == TriggerRegion::kSampled) {
    trigger.certificate_message = "not proved: the sampled region was asked for";
    return trigger;
  }
  certify_options.estimate_cct = false;
  const CertifyResult r = certify(scenario, zubov.zu.V, *zubov.level.c, certify_options);
  if (r.c_certified) {
    add_certified_region(trigger.spec, r);
    trigger.certificate_message =
        fmt::format("certified level {:.6f} ({} level proofs)", *r.c_certified, r.proofs);
  } else {
    trigger.certificate_message = "no certified level, every state judged outside: " + r.message;
  }
  return trigger;
}

}  // namespace lyapkit
