// Event location shared by integrate (2 states) and integrate_n: the earliest sign change of
// the event functions within one accepted step [t_prev, t_now], bisected on the stepper's dense
// output to event_tol (or until the bracket is one ulp wide).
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

}  // namespace lyapkit
