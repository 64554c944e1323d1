// The Dormand–Prince kernel behind integrate (solvers/flow/integrator.h), as a template on the
// state type: Eigen::Vector2d (odeint state std::array<double, 2>) or Eigen::VectorXd
// (std::vector<double>), the fixed-size one chosen for two states. Also the 2-state vector-field
// entry of the TRM tracer (solvers/domain/trm.cpp), whose fields (time-reversed, along a branch)
// are not Systems.
#pragma once

#include <fmt/format.h>

#include <Eigen/Core>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "lib/error.h"
#include "solvers/flow/event_location_internal.h"
#include "solvers/flow/integrator.h"

namespace lyapkit::internal {

// The odeint state of an Eigen state type.
template <class Vec>
struct OdeState {
  using type = std::vector<double>;
};
template <>
struct OdeState<Vec2> {
  using type = std::array<double, 2>;
};

template <class Vec>
struct IntegrationEndOf {
  double t = 0;
  Vec x;
  int event = -1;
  bool observer_stop = false;
  bool non_finite = false;
  long steps = 0;
};

// Throws Error naming `where` unless t0 < t_end are finite and (t_end − t0)/max_step is within
// kMaxIntegrationSteps.
void check_time_span(const OdeOptions& options, double t0, double t_end, const char* where);

// dopri5 with dense output from (t0, x0) to t_end of rhs(const double* x, double* dx); events
// and observer as in integrate (called with a const Vec&); `name` is the system's, for the
// stiffness message. Options and span must have been checked (OdeOptions::validate,
// check_time_span).
template <class Vec, class Rhs, class Events, class Observer>
IntegrationEndOf<Vec> dopri5(const Rhs& rhs, const Vec& x0, double t0, double t_end,
                             const OdeOptions& options, const Events& events,
                             const Observer& observer, const char* where, const std::string& name) {
  namespace odeint = boost::numeric::odeint;
  using State = typename OdeState<Vec>::type;
  constexpr bool kFixed = !std::is_same_v<State, std::vector<double>>;
  const auto to_vec = [](const State& s) {
    return Vec(Eigen::Map<const Vec>(s.data(), static_cast<Eigen::Index>(s.size())));
  };
  auto system = [&rhs](const State& x, State& dxdt, double /*t*/) {
    if constexpr (!kFixed) dxdt.resize(x.size());
    rhs(x.data(), dxdt.data());
  };
  State start;
  if constexpr (!kFixed) start.resize(static_cast<std::size_t>(x0.size()));
  for (Eigen::Index i = 0; i < x0.size(); ++i) start[static_cast<std::size_t>(i)] = x0[i];
  auto stepper = odeint::make_dense_output(options.atol, options.rtol, options.max_step,
                                           odeint::runge_kutta_dopri5<State>());
  stepper.initialize(start, t0, std::min(options.first_step, t_end - t0));

  IntegrationEndOf<Vec> end;
  end.t = t0;
  end.x = x0;
  std::vector<double> g_prev(events.size());
  for (std::size_t k = 0; k < events.size(); ++k) g_prev[k] = events[k](t0, x0);

  State buffer = start;
  auto state_at = [&](double t) {
    stepper.calc_state(t, buffer);
    return to_vec(buffer);
  };

  while (true) {
    if (end.steps >= kMaxIntegrationSteps)
      throw Error(fmt::format(
          "{}: {} steps reached only t = {:g} s of [{:g}, {:g}] s ({} is too stiff for these "
          "tolerances)",
          where, kMaxIntegrationSteps, end.t, t0, t_end, name));
    std::pair<double, double> step;
    try {
      step = stepper.do_step(system);
    } catch (const std::exception& e) {  // odeint's step-size control gave up
      throw Error(fmt::format("{}: {} at t = {:g} s: {}", where, name, end.t, e.what()));
    }
    const auto [t_prev, t_now] = step;
    ++end.steps;
    const Vec x_now = to_vec(stepper.current_state());
    if (!x_now.allFinite()) {
      end.non_finite = true;
      return end;  // (t, x) of the last accepted finite step
    }
    if (end_of_step(end, events, g_prev, t_prev, t_now, t_end, x_now, state_at, options.event_tol,
                    observer))
      return end;
  }
}

// A 2-state vector field and its callbacks.
using Field2 = std::function<Vec2(const Vec2&)>;
using EventFn2 = std::function<double(double t, const Vec2& x)>;
using StepObserver2 = std::function<bool(double t, const Vec2& x)>;

// dx/dt = f(x) on the Vector2d kernel. Throws Error as integrate, and when the state becomes
// non-finite.
IntegrationEndOf<Vec2> integrate_field(const Field2& f, const Vec2& x0, double t0, double t_end,
                                       const OdeOptions& options,
                                       const std::vector<EventFn2>& events = {},
                                       const StepObserver2& observer = {});

}  // namespace lyapkit::internal
