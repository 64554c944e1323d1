#include "solvers/domain/domain.h"

#include "lib/stopwatch.h"

namespace lyapkit {

namespace {

// Validates, then traces the domain of `dynamics`' SEP and its figures.
template <class Model>
TracedDomain trace(const Model& model, const TrmOptions& trm_options, const OmegaCrOptions& omega,
                   bool periodic, std::optional<DomainModel> names) {
  trm_options.validate("trm");
  if (periodic) {
    omega.validate("omega_cr");
    omega.check_scan_lines("omega_cr", trm_options.omega_lo, trm_options.omega_hi);
  }
  Stopwatch clock;
  TracedDomain d{trm(model, trm_options), 0, std::nullopt, omega, 0, 0, std::move(names)};
  d.trm_seconds = clock.seconds();
  d.area = d.domain.area();
  if (periodic) d.omega_cr = omega_cr(d.domain, omega);
  d.seconds = clock.seconds();
  return d;
}

}  // namespace

DomainModel domain_model(const ModelFile& file) {
  const System& post = file.stage(Stage::kPostFault);
  DomainModel m{file.name(), file.source(), {}, {}, volume_unit(post), post.states()[0].period};
  for (const StateInfo& s : post.states()) {
    m.states.push_back(s.name);
    m.units.push_back(s.unit.empty() ? "1" : s.unit);
  }
  return m;
}

TracedDomain traced_domain(const GflModel& model, const TrmOptions& trm,
                           const OmegaCrOptions& omega) {
  return trace(model, trm, omega, true, std::nullopt);
}

TracedDomain traced_domain(const ModelFile& file, const TrmOptions& trm,
                           const OmegaCrOptions& omega) {
  DomainModel names = domain_model(file);
  const bool periodic = names.period.has_value();
  return trace(file.scenario(), trm, omega, periodic, std::move(names));
}

SampledDomain sampled_domain(const ModelFile& file, const DomainSampleOptions& options) {
  const Eigen::VectorXd& sep = file.scenario().post_fault_equilibrium();
  Stopwatch clock;
  DomainSample sample = sample_reference_domain(file.stage(Stage::kPostFault), sep, options);
  return {std::move(sample), sep, clock.seconds(), domain_model(file)};
}

}  // namespace lyapkit
