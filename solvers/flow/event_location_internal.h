// The step-end decision of the integration kernel (solvers/flow/integrator_internal.h): after each
// accepted step [t_prev, t_now], the earliest sign change of the event functions within it,
// bisected on the stepper's dense output to event_tol (or until the bracket is one ulp wide); else
// t_end reached; else the observer's stop.
#pragma once

#include <cstddef>
#include <vector>

namespace lyapkit {

struct StepEvent {
  int index = -1;  // the event that fired first; -1: none in this step
  double t = 0;    // s, its time (the right end of the final bracket)
};

// g_prev holds each event's value at t_prev on entry and at t_now on return; state_at(t) is the
// dense-output state inside the step.
template <class Events, class State, class StateAt>
StepEvent first_event_in_step(const Events& events, std::vector<double>& g_prev, double t_prev,
                              double t_now, const State& x_now, StateAt&& state_at,
                              double event_tol) {
  StepEvent fired{-1, t_now};
  for (std::size_t k = 0; k < events.size(); ++k) {
    const double g_now = events[k](t_now, x_now);
    if ((g_prev[k] < 0) != (g_now < 0)) {
      double lo = t_prev, hi = t_now;
      const bool lo_negative = g_prev[k] < 0;
      while (hi - lo > event_tol) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;  // the bracket is one ulp wide
        ((events[k](mid, state_at(mid)) < 0) == lo_negative ? lo : hi) = mid;
      }
      if (hi <= fired.t) {
        fired.t = hi;
        fired.index = static_cast<int>(k);
      }
    }
    g_prev[k] = g_now;
  }
  return fired;
}

// How an accepted step ends the integration, applied to `end` (an IntegrationEnd or
// internal::IntegrationEndOf: t, x, event, observer_stop): at the first event in the step if it is
// at or before t_end, else at t_end once the step reaches it, else at t_now if the observer asks.
// Otherwise (t, x) become the step's end and false is returned: integrate on.
template <class End, class Events, class State, class StateAt, class Observer>
bool end_of_step(End& end, const Events& events, std::vector<double>& g_prev, double t_prev,
                 double t_now, double t_end, const State& x_now, StateAt&& state_at,
                 double event_tol, const Observer& observer) {
  const StepEvent fired =
      first_event_in_step(events, g_prev, t_prev, t_now, x_now, state_at, event_tol);
  if (fired.index >= 0 && fired.t <= t_end) {
    end.t = fired.t;
    end.x = state_at(fired.t);
    end.event = fired.index;
    return true;
  }
  if (t_now >= t_end) {
    end.t = t_end;
    end.x = state_at(t_end);
    return true;
  }
  end.t = t_now;
  end.x = x_now;
  if (observer && !observer(t_now, x_now)) {
    end.observer_stop = true;
    return true;
  }
  return false;
}

}  // namespace lyapkit
