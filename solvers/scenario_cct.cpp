#include "solvers/scenario_cct.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "solvers/integrator_n.h"
#include "solvers/scenario_fate.h"

namespace lyapkit {

namespace {

void validate(const FaultScenario& scenario, const CctOptions& options, const char* where) {
  options.validate();
  options.classify.validate(where);
  if (!scenario.has_fault())
    throw Error(
        fmt::format("{}: {} has no fault stage (no [fault] in its model file), so it has "
                    "no clearing time",
                    where, scenario.stage(Stage::kPreFault).name()));
}

Eigen::VectorXd clearing_state_checked(const FaultScenario& scenario, double t_c,
                                       const CctOptions& options) {
  const bool jumps = options.switching_jumps;
  const Eigen::VectorXd start = jumps ? scenario.fault_start() : scenario.pre_fault_equilibrium();
  Eigen::VectorXd x = start;
  if (t_c > 0) {
    const IntegrationEndN end = integrate_n(scenario.stage(Stage::kFault), start, 0.0, t_c,
                                            options.classify.ode, {}, {}, "clearing_state_n");
    if (end.non_finite)
      throw Error(
          fmt::format("clearing_state_n: the fault-on state became non-finite at {:g} s", end.t));
    x = end.x;
  }
  return jumps ? scenario.jump(x, Stage::kFault, Stage::kPostFault) : x;
}

bool stable_checked(const FaultScenario& scenario, double t_c, const CctOptions& options) {
  const Outcome outcome =
      classify_n(scenario.stage(Stage::kPostFault), scenario.post_fault_equilibrium(),
                 clearing_state_checked(scenario, t_c, options), options.classify);
  if (!outcome.settled) return false;
  for (int k : outcome.shifts)
    if (k != 0) return false;
  return true;
}

void check_clearing_time(double t_c, const char* where) {
  if (!(t_c >= 0 && t_c <= kMaxClearingTime))
    throw Error(fmt::format("{}: the clearing time must be in [0, {:g}] s, got {:g}", where,
                            kMaxClearingTime, t_c));
}

}  // namespace

Eigen::VectorXd clearing_state_n(const FaultScenario& scenario, double t_c,
                                 const CctOptions& options) {
  validate(scenario, options, "clearing_state_n");
  check_clearing_time(t_c, "clearing_state_n");
  return clearing_state_checked(scenario, t_c, options);
}

bool stable_after_clearing_n(const FaultScenario& scenario, double t_c, const CctOptions& options) {
  validate(scenario, options, "stable_after_clearing_n");
  check_clearing_time(t_c, "stable_after_clearing_n");
  return stable_checked(scenario, t_c, options);
}

CctResult real_cct(const FaultScenario& scenario, const CctOptions& options) {
  validate(scenario, options, "real_cct");
  return first_instability([&](double t_c) { return stable_checked(scenario, t_c, options); },
                           options);
}

}  // namespace lyapkit
