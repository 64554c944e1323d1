#include "solvers/flow/ecct.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lib/error.h"
#include "solvers/flow/integrator.h"

namespace lyapkit {

void EcctOptions::validate(const char* where) const {
  if (!(t_max > 0 && t_max <= kMaxClearingTime))
    throw Error(
        fmt::format("{}: t_max must be in (0, {:g}] s, got {:g}", where, kMaxClearingTime, t_max));
  ode.validate(where);
  cct.validate("cct");
}

EcctOptions ecct_options(const std::optional<double>& t_max, const char* where) {
  EcctOptions o;
  if (t_max) {
    o.t_max = *t_max;
    o.cct.t_max = std::max(o.cct.t_max, *t_max);
  }
  o.validate(where);
  return o;
}

EcctRegion EcctRegion::level_crossing(ScalarField V, double c) {
  EcctRegion r;
  r.V = std::move(V);
  r.c = c;
  return r;
}

EcctRegion sampled_ecct_region(const FaultScenario& scenario, const Polynomial& V, double c,
                               double radius) {
  if (V.dimension() != scenario.dimension())
    throw Error(fmt::format("ecct: V has {} variables, the model {} states", V.dimension(),
                            scenario.dimension()));
  if (!std::isfinite(c)) throw Error(fmt::format("ecct: critical level must be finite, got {}", c));
  std::vector<std::optional<double>> periods;
  for (const StateInfo& s : scenario.stage(Stage::kPostFault).states()) periods.push_back(s.period);
  const LyapunovRegion region{V, c, scenario.post_fault_equilibrium(), periods,
                              level_domain(V, radius)};
  return {[region](const Eigen::VectorXd& x) { return region.contains(x); },
          fmt::format("the sampled region {{V <= {:g}}} (segment test, not proved)", c)};
}

namespace {

void validate(const FaultScenario& scenario, const EcctRegion& region, const EcctOptions& options) {
  if (region.V && !std::isfinite(region.c))
    throw Error(fmt::format("ecct: critical level must be finite, got {}", region.c));
  if (!region.V && !region.contains) throw Error("ecct: no region given");
  options.validate("ecct");
  options.cct.classify.validate("ecct");
  if (!scenario.has_fault())
    throw Error(
        fmt::format("ecct: {} has no fault stage (no [fault] in its model file), so it has "
                    "no clearing time",
                    scenario.stage(Stage::kPreFault).name()));
}

// The post-clearing state of the fault-on state x.
Eigen::VectorXd cleared(const FaultScenario& scenario, const EcctOptions& options,
                        const Eigen::VectorXd& x) {
  return options.cct.switching_jumps ? scenario.jump(x, Stage::kFault, Stage::kPostFault) : x;
}

std::optional<double> level_crossing_time(const FaultScenario& scenario, const EcctRegion& region,
                                          const Eigen::VectorXd& start,
                                          const EcctOptions& options) {
  const Eigen::VectorXd& sep = scenario.post_fault_equilibrium();
  auto level = [&](const Eigen::VectorXd& x) {
    return region.V(cleared(scenario, options, x) - sep) - region.c;
  };
  if (level(start) >= 0) return 0.0;
  const EventFn event = [&](double, const StateRef& x) { return level(x); };
  const IntegrationEnd end = integrate(scenario.stage(Stage::kFault), start, 0.0, options.t_max,
                                       options.ode, {event}, {}, "ecct");
  if (end.non_finite)
    throw Error(fmt::format("ecct: the fault-on state became non-finite at {:g} s, V still below c",
                            end.t));
  if (end.event != 0) return std::nullopt;
  return end.t;
}

std::optional<double> exit_time(const FaultScenario& scenario, const EcctRegion& region,
                                const Eigen::VectorXd& start, const EcctOptions& options) {
  const System& fault = scenario.stage(Stage::kFault);
  const auto inside = [&](const Eigen::VectorXd& x) {
    return region.contains(cleared(scenario, options, x));
  };
  if (!inside(start)) return 0.0;
  // The last tested fault-on state whose x⁺ is inside, and the first whose x⁺ is not.
  double t_in = 0, t_out = 0;
  Eigen::VectorXd x_in = start;
  bool left = false;
  const StepObserver observer = [&](double t, const StateRef& x) {
    if (inside(x)) {
      t_in = t;
      x_in = x;
      return true;
    }
    t_out = t;
    left = true;
    return false;
  };
  const IntegrationEnd end =
      integrate(fault, start, 0.0, options.t_max, options.ode, {}, observer, "ecct");
  if (end.non_finite)
    throw Error(fmt::format(
        "ecct: the fault-on state became non-finite at {:g} s, the post-clearing state still "
        "inside {}",
        end.t, region.name));
  if (!left) return std::nullopt;
  while (t_out - t_in > options.ode.event_tol) {
    const double t = 0.5 * (t_in + t_out);
    if (t <= t_in || t >= t_out) break;  // the bracket is one ulp wide
    const Eigen::VectorXd x = integrate(fault, x_in, t_in, t, options.ode, {}, {}, "ecct").x;
    if (inside(x)) {
      t_in = t;
      x_in = x;
    } else {
      t_out = t;
    }
  }
  return t_out;
}

}  // namespace

std::optional<double> estimated_cct(const FaultScenario& scenario, const EcctRegion& region,
                                    const EcctOptions& options) {
  validate(scenario, region, options);
  const Eigen::VectorXd start =
      options.cct.switching_jumps ? scenario.fault_start() : scenario.pre_fault_equilibrium();
  return region.V ? level_crossing_time(scenario, region, start, options)
                  : exit_time(scenario, region, start, options);
}

EcctResult ecct(const FaultScenario& scenario, const EcctRegion& region,
                const EcctOptions& options) {
  const std::optional<double> estimate = estimated_cct(scenario, region, options);
  return compare_with_real_cct(
      estimate, real_cct(scenario, options.cct),
      region.V ? below_level(region.c)
               : fmt::format("the post-clearing state stays in {}", region.name),
      options);
}

std::string below_level(double c) { return fmt::format("V stays below c = {:g}", c); }

EcctResult compare_with_real_cct(const std::optional<double>& ecct, const CctResult& real,
                                 const std::string& stays, const EcctOptions& options) {
  EcctResult result;
  result.ecct = ecct;
  result.cct = real.cct;
  if (result.ecct && result.cct && *result.cct <= 0) {
    // The system cannot ride through any fault: no relative error is defined.
    result.conservative = *result.ecct <= *result.cct;
    result.message = fmt::format(
        "eCCT {:.6f} s, real CCT 0 s (unstable for every fault duration): no relative error",
        *result.ecct);
  } else if (result.ecct && result.cct) {
    result.error = (*result.cct - *result.ecct) / *result.cct;
    result.conservative = *result.ecct <= *result.cct;
    result.message = fmt::format("eCCT {:.6f} s, real CCT {:.6f} s, error {:+.3f}%", *result.ecct,
                                 *result.cct, 100.0 * *result.error);
  } else if (!result.ecct) {
    // Conservative is said only of an eCCT and a real CCT that are both known.
    result.message = fmt::format(
        "no eCCT: {} for fault durations up to t_max = {:g} s{}; not known to be conservative "
        "(raise t_max)",
        stays, options.t_max,
        result.cct
            ? fmt::format(" (real CCT {:.6f} s)", *result.cct)
            : fmt::format(", and the real system is stable up to {:g} s", options.cct.t_max));
  } else {
    result.message = fmt::format(
        "eCCT {:.6f} s; no real CCT up to t_max = {:g} s: not known to be conservative (raise "
        "t_max)",
        *result.ecct, options.cct.t_max);
  }
  return result;
}

}  // namespace lyapkit
