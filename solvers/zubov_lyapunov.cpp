#include "solvers/zubov_lyapunov.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "symbolic/dynamics.h"

namespace lyapkit {

void ZubovLyapunovOptions::validate(const char* where) const {
  if (degree < kMinZubovDegree || degree > kMaxZubovDegree)
    throw Error(fmt::format("{}: degree must be {}..{}, got {}", where, kMinZubovDegree,
                            kMaxZubovDegree, degree));
  if (rays < kMinLevelRays || rays > kMaxLevelRays)
    throw Error(
        fmt::format("{}: rays must be {}..{}, got {}", where, kMinLevelRays, kMaxLevelRays, rays));
}

ZubovLyapunov build_zubov_lyapunov(const GflModel& model, const ZubovLyapunovOptions& options,
                                   const char* where,
                                   const std::function<void(const std::string&)>& progress) {
  options.validate(where);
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
  if (build.level.c && !std::isfinite(*build.level.c))
    throw Error(fmt::format("{}: the critical level of V^({}) is not finite ({})", where,
                            options.degree, *build.level.c));
  return build;
}

ZubovVerdict zubov_verdict(const std::optional<double>& c, bool level_verified,
                           bool ecct_conservative) {
  ZubovVerdict v;
  v.verified = c.has_value() && level_verified;
  v.conservative = v.verified && ecct_conservative;
  return v;
}

double verified_level(const std::optional<double>& c, bool level_verified, const std::string& what,
                      const std::string& level_message) {
  if (!zubov_verdict(c, level_verified, false).verified)
    throw Error(fmt::format(
        "codegen: no verified critical level for {}, so no trigger a controller could trust: {}",
        what, level_message));
  return *c;
}

std::vector<int> zubov_degree_sweep(int first, int last, int step, const char* where) {
  if (!(kMinZubovDegree <= first && first <= last && last <= kMaxZubovDegree && step >= 1))
    throw Error(
        fmt::format("{}: degrees A:B:S must have {} <= A <= B <= {} and S >= 1, got {}:{}:{}",
                    where, kMinZubovDegree, kMaxZubovDegree, first, last, step));
  std::vector<int> degrees;
  for (int m = first; m <= last; m += step) {
    degrees.push_back(m);
    if (last - m < step) break;  // m + step would pass last (or overflow)
  }
  return degrees;
}

}  // namespace lyapkit
