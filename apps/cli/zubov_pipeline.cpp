#include "apps/cli/zubov_pipeline.h"

#include <fmt/format.h>

#include "lib/error.h"
#include "symbolic/dynamics.h"

namespace lyapkit::cli {

ZubovBuild build_zubov(const GflModel& model, const ZubovBuildOptions& options, const char* where,
                       const std::function<void(const std::string&)>& progress) {
  if (options.degree < kMinZubovDegree || options.degree > kMaxZubovDegree)
    throw Error(fmt::format("{}: --degree must be {}..{}, got {}", where, kMinZubovDegree,
                            kMaxZubovDegree, options.degree));
  const StageModel& post = model.stage(Stage::kPostFault);
  ZubovOptions zo;
  zo.degree = options.degree;
  zo.q = options.phi;
  zo.arithmetic = options.arithmetic;
  zo.form = options.form;
  const TaylorSystem system = taylor_gfl(post, model.sep_delta(), {options.degree - 1});
  ZubovBuild build{zubov(system, zo), {}};
  if (progress)
    progress(fmt::format("M = {}: V built, finding the critical level", options.degree));
  CriticalLevelOptions lo;
  lo.rays = options.rays;
  build.level = critical_level(build.zu.V, post_fault_field(model), lo);
  return build;
}

}  // namespace lyapkit::cli
