// The stability domain of `lyapkit sd` (SPEC §2, §8): traced by TRM inside its box with its area
// and ω_cr (the built-in GFL converter or a 2-state model file), or sampled by simulation for a
// model of more than 2 states. solvers/domain/domain_report.h prints them.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "solvers/domain/omega_cr.h"
#include "solvers/domain/reference_domain.h"
#include "solvers/domain/trm.h"
#include "symbolic/model/model_file.h"

namespace lyapkit {

// A model file's names in a domain's report: its states and their units ("1" for a state
// without one), the unit of a volume (area) of states, and the first state's period.
struct DomainModel {
  std::string name, source;
  std::vector<std::string> states, units;
  std::string volume_unit;
  std::optional<double> period;
};
DomainModel domain_model(const ModelFile& file);

// A traced domain (TRM) inside its box, its area and, where the first state is periodic, ω_cr.
struct TracedDomain {
  StabilityDomain domain;
  double area = 0;  // of the domain inside the box (rad²/s; a model file's volume unit)
  std::optional<OmegaCrResult> omega_cr;  // empty when the first state is not periodic
  OmegaCrOptions omega;                   // the options ω_cr was found with
  double trm_seconds = 0, seconds = 0;    // the tracing's, and the whole run's
  std::optional<DomainModel> model;       // empty for the built-in GFL converter
};

// Validates the options (ω_cr's against the box, where the first state is periodic), then traces
// the domain of a 2-state scenario's post-fault SEP, its area and, where its first state is
// periodic, ω_cr; `model` names a model file's states in the report (empty for the built-in GFL
// converter). Throws Error as trm, omega_cr and the options' validate.
TracedDomain traced_domain(const FaultScenario& scenario, const TrmOptions& trm,
                           const OmegaCrOptions& omega,
                           std::optional<DomainModel> model = std::nullopt);

// The sampled reference domain of a scenario's post-fault SEP (solvers/domain/reference_domain.h),
// named by `model` in the report.
struct SampledDomain {
  DomainSample sample;
  Eigen::VectorXd sep;
  double seconds = 0;
  DomainModel model;
};
// Throws Error as sample_reference_domain.
SampledDomain sampled_domain(const FaultScenario& scenario, const DomainSampleOptions& options,
                             DomainModel model);

}  // namespace lyapkit
