#include "solvers/scenario_ecct.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "lib/error.h"
#include "solvers/integrator_n.h"
#include "solvers/scenario_cct.h"

namespace lyapkit {

EcctRegionN sampled_ecct_region(const FaultScenario& scenario, const PolynomialN& V, double c,
                                double radius) {
  if (V.dimension() != scenario.dimension())
    throw Error(fmt::format("ecct: V has {} variables, the model {} states", V.dimension(),
                            scenario.dimension()));
  if (!std::isfinite(c)) throw Error(fmt::format("ecct: critical level must be finite, got {}", c));
  std::vector<std::optional<double>> periods;
  for (const StateInfo& s : scenario.stage(Stage::kPostFault).states()) periods.push_back(s.period);
  const LyapunovRegionN region{V, c, scenario.post_fault_equilibrium(), periods, radius};
  return {[region](const Eigen::VectorXd& x) { return region.contains(x); },
          fmt::format("the sampled region {{V <= {:g}}} (segment test, not proved)", c)};
}

std::optional<double> estimated_cct(const FaultScenario& scenario, const EcctRegionN& region,
                                    const EcctOptions& options) {
  if (!region.contains) throw Error("ecct: no region given");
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
  const System& fault = scenario.stage(Stage::kFault);
  const auto inside = [&](const Eigen::VectorXd& x) {
    return region.contains(jumps ? scenario.jump(x, Stage::kFault, Stage::kPostFault) : x);
  };
  if (!inside(start)) return 0.0;
  // The last tested fault-on state whose x⁺ is inside, and the first whose x⁺ is not.
  double t_in = 0, t_out = 0;
  Eigen::VectorXd x_in = start;
  bool left = false;
  const StepObserverN observer = [&](double t, const Eigen::VectorXd& x) {
    if (inside(x)) {
      t_in = t;
      x_in = x;
      return true;
    }
    t_out = t;
    left = true;
    return false;
  };
  const IntegrationEndN end =
      integrate_n(fault, start, 0.0, options.t_max, options.ode, {}, observer, "ecct");
  if (end.non_finite)
    throw Error(fmt::format(
        "ecct: the fault-on state became non-finite at {:g} s, the post-clearing state still "
        "inside {}",
        end.t, region.name));
  if (!left) return std::nullopt;
  while (t_out - t_in > options.ode.event_tol) {
    const double t = 0.5 * (t_in + t_out);
    if (t <= t_in || t >= t_out) break;  // the bracket is one ulp wide
    const Eigen::VectorXd x = integrate_n(fault, x_in, t_in, t, options.ode, {}, {}, "ecct").x;
    if (inside(x)) {
      t_in = t;
      x_in = x;
    } else {
      t_out = t;
    }
  }
  return t_out;
}

EcctResult ecct(const FaultScenario& scenario, const EcctRegionN& region,
                const EcctOptions& options) {
  const std::optional<double> estimate = estimated_cct(scenario, region, options);
  return compare_with_real_cct(estimate, real_cct(scenario, options.cct),
                               fmt::format("the post-clearing state stays in {}", region.name),
                               options);
}

}  // namespace lyapkit
