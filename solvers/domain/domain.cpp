#include "solvers/domain/domain.h"

#include "lib/stopwatch.h"

namespace lyapkit {

DomainModel domain_model(const ModelFile& file) {
  const System& post = file.stage(Stage::kPostFault);
  DomainModel m{file.name(), file.source(), {}, {}, volume_unit(post), post.states()[0].period};
  for (const StateInfo& s : post.states()) {
    m.states.push_back(s.name);
    m.units.push_back(s.unit.empty() ? "1" : s.unit);
  }
  return m;
}

TracedDomain traced_domain(const FaultScenario& scenario, const TrmOptions& trm_options,
                           const OmegaCrOptions& omega, std::optional<DomainModel> model) {
  trm_options.validate("trm");
  const bool periodic = scenario.stage(Stage::kPostFault).states()[0].period.has_value();
  if (periodic) {
    omega.validate("omega_cr");
    omega.check_scan_lines("omega_cr", trm_options.omega_lo, trm_options.omega_hi);
  }
  Stopwatch clock;
  TracedDomain d{trm(scenario, trm_options), 0, std::nullopt, omega, 0, 0, std::move(model)};
  d.trm_seconds = clock.seconds();
  d.area = d.domain.area();
  if (periodic) d.omega_cr = omega_cr(d.domain, omega);
  d.seconds = clock.seconds();
  return d;
}

SampledDomain sampled_domain(const FaultScenario& scenario, const DomainSampleOptions& options,
                             DomainModel model) {
  const Eigen::VectorXd& sep = scenario.post_fault_equilibrium();
  Stopwatch clock;
  DomainSample sample = sample_reference_domain(scenario.stage(Stage::kPostFault), sep, options);
  return {std::move(sample), sep, clock.seconds(), std::move(model)};
}

}  // namespace lyapkit
