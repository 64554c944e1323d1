// Adaptive Dormand–Prince integration (Boost.Odeint dopri5 with dense output and error control,
// OdeOptions tolerances) of any System (lib/system.h), with located events and a per-step
// observer: the n-state counterpart of solvers/integrator.h.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "lib/system.h"
#include "solvers/integrator.h"

namespace lyapkit {

// Integration stops at the first t where g(t, x(t)) changes sign; the crossing is located on
// the dense output to OdeOptions::event_tol.
using EventFnN = std::function<double(double t, const Eigen::VectorXd& x)>;
// Called after every accepted step; returning false stops the integration there.
using StepObserverN = std::function<bool(double t, const Eigen::VectorXd& x)>;

struct IntegrationEndN {
  double t = 0;
  Eigen::VectorXd x;
  int event = -1;              // index of the event that fired, or -1
  bool observer_stop = false;  // the observer asked to stop
  bool non_finite = false;     // the next step was not finite: (t, x) is the last finite state
  long steps = 0;
};

// Integrates dx/dt = system.rhs(x) from (t0, x0) to t_end. Stops early at an event, when the
// observer asks, or when the state becomes non-finite (IntegrationEndN::non_finite). Throws
// Error naming `where` for invalid options (OdeOptions::validate), x0 of the wrong size or not
// finite, t0/t_end not finite or t_end ≤ t0, (t_end − t0)/max_step above kMaxIntegrationSteps,
// and when kMaxIntegrationSteps steps do not reach t_end (too stiff for the tolerances).
IntegrationEndN integrate_n(const System& system, const Eigen::VectorXd& x0, double t0,
                            double t_end, const OdeOptions& options,
                            const std::vector<EventFnN>& events = {},
                            const StepObserverN& observer = {}, const char* where = "integrate_n");

}  // namespace lyapkit
