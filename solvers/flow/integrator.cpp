#include "solvers/flow/integrator.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "solvers/flow/integrator_internal.h"

namespace lyapkit {

void OdeOptions::validate(const char* where) const {
  if (!(rtol >= kMinOdeRtol && rtol <= 0.1))
    throw Error(
        fmt::format("{}: ode.rtol must be in [{:g}, 0.1], got {:g}", where, kMinOdeRtol, rtol));
  const std::pair<const char*, double> positive[] = {{"atol", atol}, {"first_step", first_step}};
  for (const auto& [name, value] : positive)
    if (!(value > 0 && std::isfinite(value)))
      throw Error(fmt::format("{}: ode.{} must be a finite number > 0{}, got {:g}", where, name,
                              name[0] == 'a' ? "" : " s", value));
  if (!(max_step >= kMinOdeMaxStep && std::isfinite(max_step)))
    throw Error(fmt::format("{}: ode.max_step must be a finite number >= {:g} s, got {:g}", where,
                            kMinOdeMaxStep, max_step));
  if (!(event_tol >= kMinOdeEventTol && event_tol <= 1.0))
    throw Error(fmt::format("{}: ode.event_tol must be in [{:g}, 1] s, got {:g}", where,
                            kMinOdeEventTol, event_tol));
}

namespace internal {

void check_time_span(const OdeOptions& options, double t0, double t_end, const char* where) {
  if (!(std::isfinite(t0) && std::isfinite(t_end) && t_end > t0))
    throw Error(fmt::format("{}: the time span must be finite with t_end > t0, got [{:g}, {:g}] s",
                            where, t0, t_end));
  if ((t_end - t0) / options.max_step > static_cast<double>(kMaxIntegrationSteps))
    throw Error(fmt::format(
        "{}: {:g} s in steps of at most ode.max_step = {:g} s exceeds the budget of {} steps",
        where, t_end - t0, options.max_step, kMaxIntegrationSteps));
}

IntegrationEndOf<Vec2> integrate_field(const Field2& f, const Vec2& x0, double t0, double t_end,
                                       const OdeOptions& options,
                                       const std::vector<EventFn2>& events,
                                       const StepObserver2& observer) {
  options.validate("integrate");
  check_time_span(options, t0, t_end, "integrate");
  const auto rhs = [&f](const double* x, double* dx) {
    const Vec2 d = f(Vec2(x[0], x[1]));
    dx[0] = d[0];
    dx[1] = d[1];
  };
  const auto end = dopri5(rhs, x0, t0, t_end, options, events, observer, "integrate", "the system");
  if (end.non_finite)
    throw Error("integrate: state became non-finite (tolerances too loose or model invalid)");
  return end;
}

}  // namespace internal

IntegrationEnd integrate(const System& system, const Eigen::VectorXd& x0, double t0, double t_end,
                         const OdeOptions& options, const std::vector<EventFn>& events,
                         const StepObserver& observer, const char* where) {
  options.validate(where);
  system.require_state(x0, where);
  if (!x0.allFinite()) throw Error(fmt::format("{}: the initial state is not finite", where));
  internal::check_time_span(options, t0, t_end, where);
  const auto rhs = [&system](const double* x, double* dx) { system.rhs(x, dx); };
  const auto finish = [](auto&& e) {
    return IntegrationEnd{e.t,    Eigen::VectorXd(e.x), e.event, e.observer_stop, e.non_finite,
                          e.steps};
  };
  if (system.dimension() == 2)
    return finish(internal::dopri5(rhs, Vec2(x0), t0, t_end, options, events, observer, where,
                                   system.name()));
  return finish(
      internal::dopri5(rhs, x0, t0, t_end, options, events, observer, where, system.name()));
}

}  // namespace lyapkit
