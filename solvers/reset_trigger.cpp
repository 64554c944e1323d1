#include "solvers/reset_trigger.h"

#include "lib/error.h"

namespace lyapkit {

ResetTrigger make_reset_trigger(const ZubovLyapunov& zubov, double sep_delta) {
  if (!zubov.level.c)
    throw Error("simulate: the Zubov V has no finite critical level: " + zubov.level.message);
  ResetTrigger trigger;
  trigger.region = {zubov.zu.V, *zubov.level.c, sep_delta, true};
  trigger.level_verified = zubov.level.verified;
  trigger.level_message = zubov.level.message;
  return trigger;
}

ResetTrigger make_zubov_trigger(const GflModel& model, const ZubovLyapunovOptions& options) {
  return make_reset_trigger(build_zubov_lyapunov(model, options, "simulate"), model.sep_delta());
}

}  // namespace lyapkit
