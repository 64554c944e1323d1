#include "solvers/integrator.h"

#include <fmt/format.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "lib/error.h"
#include "solvers/event_location_internal.h"

namespace lyapkit {

namespace {

namespace odeint = boost::numeric::odeint;
using State = std::array<double, 2>;

Vec2 to_vec(const State& s) { return {s[0], s[1]}; }

}  // namespace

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

IntegrationEnd integrate(const Rhs& f, const Vec2& x0, double t0, double t_end,
                         const OdeOptions& options, const std::vector<EventFn>& events,
                         const StepObserver& observer) {
  options.validate("integrate");
  if (!(std::isfinite(t0) && std::isfinite(t_end) && t_end > t0))
    throw Error(fmt::format("integrate: need finite t0 < t_end, got t0 = {:g} s, t_end = {:g} s",
                            t0, t_end));
  if ((t_end - t0) / options.max_step > static_cast<double>(kMaxIntegrationSteps))
    throw Error(fmt::format(
        "integrate: {:g} s in steps of at most ode.max_step = {:g} s exceeds the budget of {} "
        "steps",
        t_end - t0, options.max_step, kMaxIntegrationSteps));
  auto system = [&f](const State& x, State& dxdt, double /*t*/) {
    const Vec2 d = f(to_vec(x));
    dxdt = {d[0], d[1]};
  };
  auto stepper = odeint::make_dense_output(options.atol, options.rtol, options.max_step,
                                           odeint::runge_kutta_dopri5<State>());
  stepper.initialize(State{x0[0], x0[1]}, t0, std::min(options.first_step, t_end - t0));

  IntegrationEnd end;
  end.t = t0;
  end.x = x0;
  std::vector<double> g_prev(events.size());
  for (size_t k = 0; k < events.size(); ++k) g_prev[k] = events[k](t0, x0);

  State buffer;
  auto state_at = [&](double t) {
    stepper.calc_state(t, buffer);
    return to_vec(buffer);
  };

  while (true) {
    if (end.steps >= kMaxIntegrationSteps)
      throw Error(fmt::format(
          "integrate: {} steps reached only t = {:g} s of [{:g}, {:g}] s (the system is too stiff "
          "for these tolerances)",
          kMaxIntegrationSteps, end.t, t0, t_end));
    std::pair<double, double> step;
    try {
      step = stepper.do_step(system);
    } catch (const std::exception& e) {  // odeint's step-size control gave up
      throw Error(fmt::format("integrate: at t = {:g} s: {}", end.t, e.what()));
    }
    const auto [t_prev, t_now] = step;
    ++end.steps;
    const Vec2 x_now = to_vec(stepper.current_state());
    if (!std::isfinite(x_now[0]) || !std::isfinite(x_now[1]))
      throw Error("integrate: state became non-finite (tolerances too loose or model invalid)");
    if (end_of_step(end, events, g_prev, t_prev, t_now, t_end, x_now, state_at, options.event_tol,
                    observer))
      return end;
  }
}

}  // namespace lyapkit
