#include "solvers/integrator_n.h"

#include <fmt/format.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "lib/error.h"
#include "solvers/event_location_internal.h"

namespace lyapkit {

namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

Eigen::VectorXd to_vec(const State& s) {
  return Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
}

}  // namespace

IntegrationEndN integrate_n(const System& system, const Eigen::VectorXd& x0, double t0,
                            double t_end, const OdeOptions& options,
                            const std::vector<EventFnN>& events, const StepObserverN& observer,
                            const char* where) {
  options.validate(where);
  system.require_state(x0, where);
  if (!x0.allFinite()) throw Error(fmt::format("{}: the initial state is not finite", where));
  if (!(std::isfinite(t0) && std::isfinite(t_end) && t_end > t0))
    throw Error(fmt::format("{}: the time span must be finite with t_end > t0, got [{:g}, {:g}] s",
                            where, t0, t_end));
  if ((t_end - t0) / options.max_step > static_cast<double>(kMaxIntegrationSteps))
    throw Error(fmt::format(
        "{}: {:g} s in steps of at most ode.max_step = {:g} s exceeds the budget of {} steps",
        where, t_end - t0, options.max_step, kMaxIntegrationSteps));

  auto rhs = [&system](const State& x, State& dxdt, double /*t*/) {
    dxdt.resize(x.size());
    system.rhs(x.data(), dxdt.data());
  };
  auto stepper = odeint::make_dense_output(options.atol, options.rtol, options.max_step,
                                           odeint::runge_kutta_dopri5<State>());
  stepper.initialize(State(x0.data(), x0.data() + x0.size()), t0,
                     std::min(options.first_step, t_end - t0));

  IntegrationEndN end;
  end.t = t0;
  end.x = x0;
  std::vector<double> g_prev(events.size());
  for (size_t k = 0; k < events.size(); ++k) g_prev[k] = events[k](t0, x0);

  State buffer(x0.size());
  auto state_at = [&](double t) {
    stepper.calc_state(t, buffer);
    return to_vec(buffer);
  };

  while (true) {
    if (end.steps >= kMaxIntegrationSteps)
      throw Error(fmt::format(
          "{}: {} steps reached only t = {:g} s of [{:g}, {:g}] s ({} is too stiff for these "
          "tolerances)",
          where, kMaxIntegrationSteps, end.t, t0, t_end, system.name()));
    std::pair<double, double> step;
    try {
      step = stepper.do_step(rhs);
    } catch (const std::exception& e) {  // odeint's step-size control gave up
      throw Error(fmt::format("{}: {} at t = {:g} s: {}", where, system.name(), end.t, e.what()));
    }
    const auto [t_prev, t_now] = step;
    ++end.steps;
    const Eigen::VectorXd x_now = to_vec(stepper.current_state());
    if (!x_now.allFinite()) {
      end.non_finite = true;
      return end;  // (t, x) of the last accepted finite step
    }

    if (end_of_step(end, events, g_prev, t_prev, t_now, t_end, x_now, state_at, options.event_tol,
                    observer))
      return end;
  }
}

}  // namespace lyapkit
