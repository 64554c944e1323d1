#include "solvers/cct.h"

#include <fmt/format.h>

#include "lib/error.h"

namespace lyapkit {

void CctOptions::validate() const {
  if (!(t_max > 0 && t_max <= kMaxClearingTime))
    throw Error(
        fmt::format("cct: t_max must be in (0, {:g}] s, got {:g}", kMaxClearingTime, t_max));
  const double min_step = t_max / kMaxCctScanSteps;
  if (!(scan_step >= min_step && scan_step <= t_max))
    throw Error(
        fmt::format("cct: scan_step must be in [t_max/{} = {:g}, t_max = {:g}] s (at most {} scan "
                    "simulations), got {:g}",
                    kMaxCctScanSteps, min_step, t_max, kMaxCctScanSteps, scan_step));
  if (!(tolerance >= kMinCctTolerance && tolerance <= kMaxCctTolerance))
    throw Error(fmt::format("cct: tolerance must be in [{:g}, {:g}] s, got {:g}", kMinCctTolerance,
                            kMaxCctTolerance, tolerance));
  classify.validate("cct");
}

Vec2 fault_on_state(const GflModel& model, double t, const CctOptions& options) {
  const Vec2 start = options.switching_jumps ? model.fault_start() : Vec2(model.sep_delta(), 0.0);
  if (t <= 0) return start;
  const StageModel& fault = model.stage(Stage::kFault);
  return integrate([&fault](const Vec2& x) { return fault.rhs(x); }, start, 0.0, t,
                   options.classify.ode)
      .x;
}

Vec2 clearing_state(const GflModel& model, double t_c, const CctOptions& options) {
  Vec2 x = fault_on_state(model, t_c, options);
  if (options.switching_jumps) x[1] = model.jump(x[0], x[1], Stage::kFault, Stage::kPostFault);
  return x;
}

bool stable_after_clearing(const GflModel& model, double t_c, const CctOptions& options) {
  const Outcome outcome = classify(model.stage(Stage::kPostFault), model.sep_delta(),
                                   clearing_state(model, t_c, options), options.classify);
  return outcome.settled && outcome.sep_index == 0;
}

CctResult real_cct(const GflModel& model, const CctOptions& options) {
  return first_instability([&](double t_c) { return stable_after_clearing(model, t_c, options); },
                           options);
}

CctResult first_instability(const std::function<bool(double)>& is_stable,
                            const CctOptions& options) {
  options.validate();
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
