// Adaptive Dormand–Prince integration (Boost.Odeint dopri5 with dense output) of an autonomous
// 2-state system, with located events and a per-step observer.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace lyapkit {

using Vec2 = Eigen::Vector2d;
using Rhs = std::function<Vec2(const Vec2&)>;

struct OdeOptions {
  double rtol = 1e-9;
  double atol = 1e-10;
  double max_step = 0.02;    // s
  double first_step = 1e-4;  // s
  double event_tol = 1e-10;  // s, width of the bracket that locates an event

  // Throws Error("WHERE: ode.FIELD must be ..., got X") unless rtol is in [kMinOdeRtol, 0.1],
  // atol and first_step are finite and > 0, max_step is finite and >= kMinOdeMaxStep, and
  // event_tol is in [kMinOdeEventTol, 1] s.
  void validate(const char* where) const;
};
inline constexpr double kMinOdeRtol = 1e-14, kMinOdeEventTol = 1e-13;  // -, s
// Smallest step bound accepted (s): below every time scale of these models, and with
// kMaxIntegrationSteps it would cover only 2 s.
inline constexpr double kMinOdeMaxStep = 1e-6;
// Work budget of one integration (integrate and integrate_n): accepted steps, so that no
// accepted options (a small max_step, a stiff model) run for minutes.
inline constexpr long kMaxIntegrationSteps = 2'000'000;

// Integration stops at the first t where g(t, x(t)) changes sign; the crossing is located
// on the dense output to OdeOptions::event_tol.
using EventFn = std::function<double(double t, const Vec2& x)>;
// Called after every accepted step; returning false stops the integration there.
using StepObserver = std::function<bool(double t, const Vec2& x)>;

struct IntegrationEnd {
  double t = 0;
  Vec2 x = Vec2::Zero();
  int event = -1;              // index of the event that fired, or -1
  bool observer_stop = false;  // the observer asked to stop
  long steps = 0;
};

// Integrates dx/dt = f(x) from (t0, x0) to t_end. Throws Error for invalid options
// (OdeOptions::validate), unless t0 < t_end are finite, for (t_end − t0)/max_step above
// kMaxIntegrationSteps, when kMaxIntegrationSteps steps do not reach t_end (too stiff for the
// tolerances), when odeint's step-size control gives up, or if the state becomes non-finite.
IntegrationEnd integrate(const Rhs& f, const Vec2& x0, double t0, double t_end,
                         const OdeOptions& options, const std::vector<EventFn>& events = {},
                         const StepObserver& observer = {});

}  // namespace lyapkit
