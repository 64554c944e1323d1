#include "solvers/zubov_lyapunov.h"

#include <fmt/format.h>

#include "lib/error.h"
#include "symbolic/dynamics.h"

namespace lyapkit {

ZubovLyapunov build_zubov_lyapunov(const GflModel& model, const ZubovLyapunovOptions& options,
                                   const char* where,
                                   const std::function<void(const std::string&)>& progress) {
  if (options.degree < kMinZubovDegree || options.degree > kMaxZubovDegree)
    throw Error(fmt::format("{}: --degree must be {}..{}, got {}", where, kMinZubovDegree,
                            kMaxZubovDegree, options.degree));
  const StageModel& post = model.stage(Stage::kPostFault);
  ZubovOptions zo;
  zo.degree = options.degree;
  zo.q = options.phi;
  zo.phi_higher = options.phi_higher;
  zo.arithmetic = options.arithmetic;
  zo.form = options.form;
  const TaylorSystem system = taylor_gfl(post, model.sep_delta(), {options.degree - 1});
  ZubovLyapunov build{zubov(system, zo), {}};
  if (progress)
    progress(fmt::format("M = {}: V built, finding the critical level", options.degree));
  CriticalLevelOptions lo;
  lo.rays = options.rays;
  build.level = critical_level(build.zu.V, post_fault_field(model), lo);
  return build;
}

}  // namespace lyapkit
