#include "solvers/methods/zubov_lyapunov.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/lyapunov_region.h"
#include "lib/poly/two_variable_internal.h"
#include "symbolic/dynamics.h"

namespace lyapkit {

CriticalLevelOptions ZubovLyapunovOptions::level_search(const FaultScenario& scenario) const {
  if (level) return *level;
  return scenario.stage(Stage::kPostFault).swing_form() ? CriticalLevelOptions::box_rays()
                                                        : CriticalLevelOptions::metric_rays();
}

void ZubovLyapunovOptions::validate(const char* where) const {
  if (degree < kMinZubovDegree || degree > kMaxZubovDegree)
    throw Error(fmt::format("{}: degree must be {}..{}, got {}", where, kMinZubovDegree,
                            kMaxZubovDegree, degree));
  if (level) level->validate(where);
}

ZubovLyapunov build_zubov_lyapunov(const FaultScenario& scenario,
                                   const ZubovLyapunovOptions& options, const char* where,
                                   const std::function<void(const std::string&)>& progress) {
  const int n = scenario.dimension();
  options.validate(where);
  const size_t size = static_cast<size_t>(n * (n + 1) / 2);
  if (!options.phi.empty() && options.phi.size() != size)
    throw Error(fmt::format(
        "{}: phi takes the {} coefficients of x_i x_j (i <= j) of {} states, got {} numbers", where,
        size, n, options.phi.size()));
  ZubovOptions zo;
  zo.degree = options.degree;
  zo.arithmetic = options.arithmetic;
  zo.form = options.form;
  zo.q = options.phi.empty() ? default_phi(n) : options.phi;
  zo.phi_higher = options.phi_higher;
  ZubovLyapunov build{zo.q, zubov(taylor_of(scenario, {options.degree - 1}, where), zo), {}};
  if (progress)
    progress(fmt::format("M = {}: V built, finding the critical level", options.degree));
  build.level =
      critical_level(build.zu.V, post_fault_field(scenario), options.level_search(scenario));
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
        "codegen: the critical level of {} failed its sampled check, so there is no level to "
        "prove or to decide with: {}",
        what, level_message));
  return *c;
}

EvaluatorSpec zubov_evaluator_spec(const GflModel& model, const ZubovLyapunov& build,
                                   const ZubovLyapunovOptions& options) {
  const auto& q = build.phi;
  EvaluatorSpec spec =
      gfl_evaluator_spec(build.zu.V,
                         verified_level(build.level.c, build.level.verified,
                                        fmt::format("Zubov V^({}) with phi = ({:g}, {:g}, {:g})",
                                                    options.degree, q[0], q[1], q[2]),
                                        build.level.message),
                         model.sep_delta());
  spec.method = "zubov";
  spec.inputs = {
      {"phi",
       fmt::format("q0 x1^2 + q1 x1 x2 + q2 x2^2, (q0, q1, q2) = ({}, {}, {})", q[0], q[1], q[2])},
      {"arithmetic", arithmetic_name(options.arithmetic)},
      {"level status",
       fmt::format("{} (sampled check on rays: {})", critical_level_status_name(build.level.status),
                   build.level.verified ? "passed" : "failed")},
      {"level rays", std::to_string(options.level_search(gfl_scenario(model)).rays)},
  };
  if (build.zu.status != ZubovStatus::kOk) spec.inputs.emplace_back("warning", build.zu.message);
  spec.inputs.emplace_back("rf", fmt::format("{} ohm", model.params().Rf_ohm));
  add_parameters(spec, model.params());
  return spec;
}

EvaluatorSpec zubov_evaluator_spec(const ModelFile& model, const ZubovLyapunov& build,
                                   const ZubovLyapunovOptions& options) {
  std::string phi;
  for (size_t k = 0; k < build.phi.size(); ++k)
    phi += (k ? ", " : "") + fmt::format("{}", build.phi[k]);
  EvaluatorSpec spec;
  spec.level = verified_level(
      build.level.c, build.level.verified,
      fmt::format("Zubov V^({}) of model {} with phi = ({})", options.degree, model.name(), phi),
      build.level.message);
  spec.V = build.zu.V;
  spec.equilibrium = model.scenario().post_fault_equilibrium();
  spec.domain = level_domain(spec.V, options.level_search(model.scenario()).radius);
  const System& post = model.scenario().stage(Stage::kPostFault);
  spec.states = post.states();
  spec.model = EvaluatorModel{model.name(), model.description()};
  spec.method = "zubov";
  spec.inputs = {
      {"model file", model.source()},
      {"phi", fmt::format("coefficients of x_i x_j (i <= j, graded order) = ({})", phi)},
      {"arithmetic", arithmetic_name(options.arithmetic)},
      {"level status", fmt::format("{} (sampled check on rays: passed)",
                                   critical_level_status_name(build.level.status))},
      {"level directions", std::to_string(options.level_search(model.scenario()).directions)},
  };
  if (build.zu.status != ZubovStatus::kOk) spec.inputs.emplace_back("warning", build.zu.message);
  for (const auto& p : post.parameters())
    spec.parameters.emplace_back(p.name, fmt::format("{}", p.value));
  return spec;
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
