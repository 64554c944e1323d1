#include "solvers/reset_trigger.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "lib/units.h"
#include "symbolic/dynamics.h"
#include "symbolic/zubov.h"

namespace lyapkit {

double wrap_angle(double delta) {
  double w = std::remainder(delta, 2.0 * kPi);  // [−π, π]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

double ResetTrigger::value(double delta, double omega) const {
  return V.value(wrap_angle(delta - sep_delta), omega);
}

bool ResetTrigger::inside(double delta, double omega) const {
  const double x1 = wrap_angle(delta - sep_delta);
  for (int k = kRaySamples; k >= 1; --k) {
    const double s = static_cast<double>(k) / kRaySamples;
    if (!(V.value(s * x1, s * omega) <= c)) return false;
  }
  return true;
}

ResetTrigger make_reset_trigger(const Polynomial2& V, const CriticalLevelResult& level,
                                double sep_delta) {
  if (!level.c) throw Error("simulate: the Zubov V has no finite critical level: " + level.message);
  ResetTrigger trigger;
  trigger.V = V;
  trigger.c = *level.c;
  trigger.sep_delta = sep_delta;
  trigger.level_verified = level.verified;
  trigger.level_message = level.message;
  return trigger;
}

ResetTrigger make_zubov_trigger(const GflModel& model, const ResetTriggerOptions& options) {
  if (options.degree < kMinZubovDegree || options.degree > kMaxZubovDegree)
    throw Error(fmt::format("simulate: Zubov degree must be {}..{}, got {}", kMinZubovDegree,
                            kMaxZubovDegree, options.degree));
  // The same steps as `lyapkit zubov` (apps/cli/cmd_zubov.cpp).
  const StageModel& post = model.stage(Stage::kPostFault);
  ZubovOptions zo;
  zo.degree = options.degree;
  zo.q = options.q;
  const TaylorSystem system = taylor_gfl(post, model.sep_delta(), {options.degree - 1});
  const Polynomial2 V = zubov(system, zo).V;
  return make_reset_trigger(V, critical_level(V, post_fault_field(model), options.level),
                            model.sep_delta());
}

}  // namespace lyapkit
