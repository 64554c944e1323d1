#include "solvers/scenario_ecct.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "solvers/integrator_n.h"
#include "solvers/scenario_cct.h"

namespace lyapkit {

std::optional<double> estimated_cct(const FaultScenario& scenario, const PolynomialN& V, double c,
                                    const EcctOptions& options) {
  if (V.dimension() != scenario.dimension())
    throw Error(fmt::format("ecct: V has {} variables, the model {} states", V.dimension(),
                            scenario.dimension()));
  if (!std::isfinite(c)) throw Error(fmt::format("ecct: critical level must be finite, got {}", c));
  if (!(options.t_max > 0 && options.t_max <= kMaxClearingTime))
    throw Error(fmt::format("ecct: t_max must be in (0, {:g}] s, got {:g}", kMaxClearingTime,
                            options.t_max));
  options.ode.validate("ecct");
  options.cct.validate();
  options.cct.classify.validate("ecct");
  if (!scenario.has_fault())
    throw Error(
        fmt::format("ecct: {} has no fault stage (no [fault] in its model file), so it has "
                    "no clearing time",
                    scenario.stage(Stage::kPreFault).name()));
  const bool jumps = options.cct.switching_jumps;
  const Eigen::VectorXd start = jumps ? scenario.fault_start() : scenario.pre_fault_equilibrium();
  const Eigen::VectorXd& sep = scenario.post_fault_equilibrium();
  auto level = [&](const Eigen::VectorXd& x) {
    const Eigen::VectorXd cleared = jumps ? scenario.jump(x, Stage::kFault, Stage::kPostFault) : x;
    return V.value(cleared - sep) - c;
  };
  if (level(start) >= 0) return 0.0;
  const EventFnN event = [&](double, const Eigen::VectorXd& x) { return level(x); };
  const IntegrationEndN end = integrate_n(scenario.stage(Stage::kFault), start, 0.0, options.t_max,
                                          options.ode, {event}, {}, "ecct");
  if (end.non_finite)
    throw Error(fmt::format(
        "ecct: the fault-on state became non-finite at {:g} s, still inside V <= c", end.t));
  if (end.event != 0) return std::nullopt;
  return end.t;
}

EcctResult ecct(const FaultScenario& scenario, const PolynomialN& V, double c,
                const EcctOptions& options) {
  const std::optional<double> estimate = estimated_cct(scenario, V, c, options);
  return compare_with_real_cct(estimate, real_cct(scenario, options.cct), c, options);
}

}  // namespace lyapkit
