#include "solvers/flow/cct.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "lib/stopwatch.h"
#include "solvers/flow/integrator.h"

namespace lyapkit {

void CctOptions::validate(const char* where) const {
  if (!(t_max > 0 && t_max <= kMaxClearingTime))
    throw Error(
        fmt::format("{}: t_max must be in (0, {:g}] s, got {:g}", where, kMaxClearingTime, t_max));
  const double min_step = t_max / kMaxCctScanSteps;
  if (!(scan_step >= min_step && scan_step <= t_max))
    throw Error(
        fmt::format("{}: scan_step must be in [t_max/{} = {:g}, t_max = {:g}] s (at most {} scan "
                    "simulations), got {:g}",
                    where, kMaxCctScanSteps, min_step, t_max, kMaxCctScanSteps, scan_step));
  if (!(tolerance >= kMinCctTolerance && tolerance <= kMaxCctTolerance))
    throw Error(fmt::format("{}: tolerance must be in [{:g}, {:g}] s, got {:g}", where,
                            kMinCctTolerance, kMaxCctTolerance, tolerance));
  classify.validate(where);
}

namespace {

void validate(const FaultScenario& scenario, const CctOptions& options, const char* where) {
  options.validate("cct");
  options.classify.validate(where);
  if (!scenario.has_fault())
    throw Error(
        fmt::format("{}: {} has no fault stage (no [fault] in its model file), so it has "
                    "no clearing time",
                    where, scenario.stage(Stage::kPreFault).name()));
}

void check_clearing_time(double t_c, const char* where) {
  if (!(t_c >= 0 && t_c <= kMaxClearingTime))
    throw Error(fmt::format("{}: the clearing time must be in [0, {:g}] s, got {:g}", where,
                            kMaxClearingTime, t_c));
}

Eigen::VectorXd fault_on_checked(const FaultScenario& scenario, double t, const CctOptions& options,
                                 const char* where) {
  const Eigen::VectorXd start =
      options.switching_jumps ? scenario.fault_start() : scenario.pre_fault_equilibrium();
  if (!(t > 0)) return start;
  const IntegrationEnd end =
      integrate(scenario.stage(Stage::kFault), start, 0.0, t, options.classify.ode, {}, {}, where);
  if (end.non_finite)
    throw Error(fmt::format("{}: the fault-on state became non-finite at {:g} s", where, end.t));
  return end.x;
}

Eigen::VectorXd clearing_checked(const FaultScenario& scenario, double t_c,
                                 const CctOptions& options, const char* where) {
  const Eigen::VectorXd x = fault_on_checked(scenario, t_c, options, where);
  return options.switching_jumps ? scenario.jump(x, Stage::kFault, Stage::kPostFault) : x;
}

bool stable_checked(const FaultScenario& scenario, double t_c, const CctOptions& options,
                    const char* where) {
  const Outcome outcome =
      classify(scenario.stage(Stage::kPostFault), scenario.post_fault_equilibrium(),
               clearing_checked(scenario, t_c, options, where), options.classify);
  if (!outcome.settled) return false;
  for (int k : outcome.shifts)
    if (k != 0) return false;
  return true;
}

}  // namespace

Eigen::VectorXd fault_on_state(const FaultScenario& scenario, double t, const CctOptions& options) {
  validate(scenario, options, "fault_on_state");
  check_clearing_time(t, "fault_on_state");
  return fault_on_checked(scenario, t, options, "fault_on_state");
}

Eigen::VectorXd clearing_state(const FaultScenario& scenario, double t_c,
                               const CctOptions& options) {
  validate(scenario, options, "clearing_state");
  check_clearing_time(t_c, "clearing_state");
  return clearing_checked(scenario, t_c, options, "clearing_state");
}

bool stable_after_clearing(const FaultScenario& scenario, double t_c, const CctOptions& options) {
  validate(scenario, options, "stable_after_clearing");
  check_clearing_time(t_c, "stable_after_clearing");
  return stable_checked(scenario, t_c, options, "stable_after_clearing");
}

CctResult real_cct(const FaultScenario& scenario, const CctOptions& options) {
  validate(scenario, options, "real_cct");
  const Stopwatch clock;
  CctResult r = first_instability(
      [&](double t_c) { return stable_checked(scenario, t_c, options, "real_cct"); }, options);
  r.switching_jumps = options.switching_jumps && scenario.has_jump();
  r.seconds = clock.seconds();
  return r;
}

CctResult first_instability(const std::function<bool(double)>& is_stable,
                            const CctOptions& options) {
  options.validate("cct");
  CctResult result;
  auto stable = [&](double t_c) {
    ++result.simulations;
    return is_stable(t_c);
  };
  double lo = 0.0, hi = 0.0;
  for (double t = options.scan_step;; t += options.scan_step) {
    if (t > options.t_max) {
      result.stable_tc = options.t_max;
      result.message = fmt::format("stable for every clearing time up to {} s", options.t_max);
      return result;
    }
    if (!stable(t)) {
      hi = t;
      break;
    }
    lo = t;
  }
  while (hi - lo > options.tolerance) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  result.cct = lo;
  result.stable_tc = lo;
  result.unstable_tc = hi;
  result.message = fmt::format("cct in [{:.6f}, {:.6f}] s", lo, hi);
  return result;
}

}  // namespace lyapkit
