// Adaptive Dormand–Prince integration (Boost.Odeint dopri5 with dense output and error control)
// of any System (lib/system.h), with located events and a per-step observer. Two-state systems
// run on a fixed-size Eigen::Vector2d kernel (solvers/flow/integrator_internal.h), others on
// Eigen::VectorXd: the same arithmetic, without heap state per step.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "lib/system.h"

namespace lyapkit {

using Vec2 = Eigen::Vector2d;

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
// Work budget of one integration: accepted steps, so that no accepted options (a small
// max_step, a stiff model) run for minutes.
inline constexpr long kMaxIntegrationSteps = 2'000'000;

// The state as the callbacks see it (absolute states; a Vector2d binds without a copy).
using StateRef = Eigen::Ref<const Eigen::VectorXd>;
// Integration stops at the first t where g(t, x(t)) changes sign; the crossing is located on
// the dense output to OdeOptions::event_tol.
using EventFn = std::function<double(double t, const StateRef& x)>;
// Called after every accepted step; returning false stops the integration there.
using StepObserver = std::function<bool(double t, const StateRef& x)>;

struct IntegrationEnd {
  double t = 0;
  Eigen::VectorXd x;
  int event = -1;              // index of the event that fired, or -1
  bool observer_stop = false;  // the observer asked to stop
  bool non_finite = false;     // the next step was not finite: (t, x) is the last finite state
  long steps = 0;
};

// Integrates dx/dt = system.rhs(x) from (t0, x0) to t_end. Stops early at an event, when the
// observer asks, or when the state becomes non-finite (IntegrationEnd::non_finite). Throws
// Error naming `where` for invalid options (OdeOptions::validate), x0 of the wrong size or not
// finite, t0/t_end not finite or t_end ≤ t0, (t_end − t0)/max_step above kMaxIntegrationSteps,
// when kMaxIntegrationSteps steps do not reach t_end (too stiff for the tolerances), and when
// odeint's step-size control gives up.
IntegrationEnd integrate(const System& system, const Eigen::VectorXd& x0, double t0, double t_end,
                         const OdeOptions& options, const std::vector<EventFn>& events = {},
                         const StepObserver& observer = {}, const char* where = "integrate");

}  // namespace lyapkit
