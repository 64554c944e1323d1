#include "solvers/ecct.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "lib/error.h"
#include "solvers/integrator.h"

namespace lyapkit {

void EcctOptions::validate(const char* where) const {
  if (!(t_max > 0 && t_max <= kMaxClearingTime))
    throw Error(
        fmt::format("{}: t_max must be in (0, {:g}] s, got {:g}", where, kMaxClearingTime, t_max));
  ode.validate(where);
  cct.validate();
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

std::optional<double> estimated_cct(const GflModel& model, const ScalarField& V, double c,
                                    const EcctOptions& options) {
  if (!std::isfinite(c)) throw Error(fmt::format("ecct: critical level must be finite, got {}", c));
  if (!V) throw Error("ecct: no Lyapunov function given");
  options.validate("ecct");
  const bool jumps = options.cct.switching_jumps;
  const Vec2 start = jumps ? model.fault_start() : Vec2(model.sep_delta(), 0.0);
  const StageModel& fault = model.stage(Stage::kFault);
  const double sep = model.sep_delta();
  auto level = [&](const Vec2& x) {
    const double omega = jumps ? model.jump(x[0], x[1], Stage::kFault, Stage::kPostFault) : x[1];
    return V(Vec2(x[0] - sep, omega)) - c;
  };
  if (level(start) >= 0) return 0.0;
  const EventFn event = [&](double, const Vec2& x) { return level(x); };
  const IntegrationEnd end = integrate([&fault](const Vec2& x) { return fault.rhs(x); }, start, 0.0,
                                       options.t_max, options.ode, {event});
  if (end.event != 0) return std::nullopt;
  return end.t;
}

EcctResult ecct(const GflModel& model, const ScalarField& V, double c, const EcctOptions& options) {
  const std::optional<double> estimate = estimated_cct(model, V, c, options);
  return compare_with_real_cct(estimate, real_cct(model, options.cct), below_level(c), options);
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

EcctResult ecct(const GflModel& model, const Polynomial2& V, double c, const EcctOptions& options) {
  return ecct(
      model, [&V](const Vec2& x) { return V.value(x[0], x[1]); }, c, options);
}

}  // namespace lyapkit
