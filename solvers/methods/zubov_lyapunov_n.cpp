#include "solvers/methods/zubov_lyapunov_n.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "lib/lyapunov_region.h"

namespace lyapkit {

void ZubovLyapunovNOptions::validate(const char* where) const {
  if (degree < kMinZubovDegree || degree > kMaxZubovDegree)
    throw Error(fmt::format("{}: degree must be {}..{}, got {}", where, kMinZubovDegree,
                            kMaxZubovDegree, degree));
  level.validate("critical_level");
}

ZubovLyapunovN build_zubov_lyapunov(const ModelFile& model, const ZubovLyapunovNOptions& options,
                                    const char* where,
                                    const std::function<void(const std::string&)>& progress) {
  const int n = model.dimension();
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
  ZubovLyapunovN build{zo.q, zubov(model.taylor({options.degree - 1}), zo), {}};
  if (progress)
    progress(fmt::format("M = {}: V built, finding the critical level", options.degree));
  const FaultScenario& scenario = model.scenario();
  build.level = critical_level(
      build.zu.V,
      shifted_field(scenario.stage(Stage::kPostFault), scenario.post_fault_equilibrium()),
      options.level);
  if (build.level.c && !std::isfinite(*build.level.c))
    throw Error(fmt::format("{}: the critical level of V^({}) is not finite ({})", where,
                            options.degree, *build.level.c));
  return build;
}

ZubovAssessmentN assess_zubov(const ModelFile& model, const ZubovLyapunovN& build,
                              const ZubovAssessmentNOptions& options,
                              const std::optional<EcctRegion>& ecct_region) {
  const FaultScenario& scenario = model.scenario();
  const System& post = scenario.stage(Stage::kPostFault);
  ZubovAssessmentN a;
  a.verdict = build.verdict();
  if (a.verdict.verified && scenario.has_fault()) {
    a.ecct = ecct(scenario,
                  ecct_region ? *ecct_region
                              : sampled_ecct_region(scenario, build.zu.V, *build.level.c,
                                                    options.region.radius),
                  options.ecct);
    a.verdict = build.verdict(a.ecct->conservative);
  }
  if (model.dimension() == 2) {
    a.exact = exact_domain_area(scenario);
    a.reference_method = a.exact.area
                             ? fmt::format(
                                   "exact domain by trajectory reversing (TRM): area {:.6g}"
                                   "{} in its default box",
                                   *a.exact.area, unit_suffix(volume_unit(post)))
                             : "exact domain by trajectory reversing (TRM): not resolved";
    if (!build.level.c) {
      a.coverage.note = "no critical level";
      return a;
    }
    a.area = sublevel_area(build.zu.V, *build.level.c, options.region);
    a.coverage = coverage(*a.area, a.exact);
    return a;
  }
  a.reference = sample_reference_domain(post, scenario.post_fault_equilibrium(), options.reference);
  a.reference_method = a.reference.method;
  if (!build.level.c) {
    a.coverage.note = "no critical level";
    return a;
  }
  // Not wrapped: the reference counts a point settling on the SEP shifted by a period as not
  // settled, so the region is the star-shaped part about the SEP itself.
  const LyapunovRegion region{build.zu.V,
                              *build.level.c,
                              scenario.post_fault_equilibrium(),
                              {},
                              level_domain(build.zu.V, kLevelRadius)};
  a.coverage =
      sample_coverage(a.reference, [&](const Eigen::VectorXd& x) { return region.contains(x); });
  return a;
}

EvaluatorSpec zubov_evaluator_spec(const ModelFile& model, const ZubovLyapunovN& build,
                                   const ZubovLyapunovNOptions& options) {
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
  spec.domain = level_domain(spec.V, options.level.radius);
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
      {"level directions", std::to_string(options.level.directions)},
  };
  if (build.zu.status != ZubovStatus::kOk) spec.inputs.emplace_back("warning", build.zu.message);
  for (const auto& p : post.parameters())
    spec.parameters.emplace_back(p.name, fmt::format("{}", p.value));
  return spec;
}

}  // namespace lyapkit
