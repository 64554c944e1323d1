// lyapkit.ablm (`lyapkit ablm`) and lyapkit.AblmFunction: the built-in GFL's ABLM V, its level,
// eCCT and the sampled points where it is not a Lyapunov function. The GIL is released while
// computing.
#include "solvers/gfl/ablm.h"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/stopwatch.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/lyapunov_check.h"

namespace lyapkit::python {

namespace {

Result ablm_command(const std::string& approx, const std::optional<double>& rf,
                    const OptionalParams& params, const std::optional<double>& t_max) {
  Stopwatch clock;
  const Params p = with_rf(params, rf, "ablm");
  const EcctOptions eo = ecct_options(t_max, "ablm");
  AblmApproximation approximation;
  if (approx == "ray")
    approximation = AblmApproximation::kRay;
  else if (approx == "trapezoid")
    approximation = AblmApproximation::kTrapezoid;
  else if (approx == "none")
    approximation = AblmApproximation::kNone;
  else
    throw Error(fmt::format("ablm: approx must be ray, trapezoid or none, got '{}'", approx));
  const GflModel model(p);
  const AblmFunction V(model.stage(Stage::kPostFault), model.sep_delta(), approximation);
  const double c = V.critical_level();
  EcctResult e;
  std::vector<LyapunovViolation> violations;
  {
    py::gil_scoped_release release;
    const ScalarField value = [&V](const Vec2& x) { return V.value(x); };
    e = ecct(gfl_scenario(model), EcctRegion::level_crossing(value, c), eo);
    violations = lyapunov_violations(value, c, post_fault_field(model));
  }
  const std::optional<LyapunovViolation> violation = worst_violation(violations);
  py::dict d;
  d["approx"] = ablm_approximation_name(approximation);
  d["rf_ohm"] = p.Rf_ohm;
  d["c"] = c;
  d["closest_uep"] = V.closest_uep();
  d["ecct"] = optional_number(e.ecct);
  d["cct"] = optional_number(e.cct);
  d["error"] = optional_number(e.error);
  d["ecct_message"] = e.message;
  d["conservative"] = false;  // SPEC §4: ABLM estimates are radical
  d["estimate_below_real"] = e.ecct && e.cct && *e.ecct <= *e.cct;
  if (violation) {
    py::dict v;
    v["x"] = pair(violation->x[0], violation->x[1]);
    v["vdot"] = violation->vdot;
    v["value"] = violation->value;
    d["lyapunov_violation"] = v;
  } else {
    d["lyapunov_violation"] = py::none();
  }
  // Every sample of the origin's part of {V < c} where V̇ > 0: rows (x1 rad, x2 rad/s, V̇).
  py::array_t<double> table({static_cast<py::ssize_t>(violations.size()), py::ssize_t{3}});
  auto rows = table.mutable_unchecked<2>();
  for (size_t k = 0; k < violations.size(); ++k) {
    rows(k, 0) = violations[k].x[0];
    rows(k, 1) = violations[k].x[1];
    rows(k, 2) = violations[k].vdot;
  }
  d["violations"] = table;
  d["V"] = py::cast(V);
  d["sep_delta"] = model.sep_delta();
  d["seconds"] = clock.seconds();
  return Result("Ablm", d);
}

}  // namespace

void bind_ablm(py::module_& m) {
  using py::arg;
  const py::none none;
  py::class_<AblmFunction>(m, "AblmFunction",
                           "An ABLM V(x1, x2) (eq. (5) with (7) or (8)) in shifted coordinates "
                           "x1 = delta - delta_s (rad), x2 = omega (rad/s).")
      .def(
          "__call__",
          [](AblmFunction& V, const py::object& x1, const py::object& x2) {
            // Non-const: pybind11 2.10's vectorize cannot pass a const reference through.
            static auto value = py::vectorize([](AblmFunction& V, double x1, double x2) {
              return V.value(Eigen::Vector2d(x1, x2));
            });
            const auto [a, b] = point_arrays(x1, x2, "AblmFunction");
            return value(V, a, b);
          },
          arg("x1"), arg("x2"), "V at (x1, x2); broadcasts over NumPy arrays (C++)")
      .def_property_readonly("critical_level", &AblmFunction::critical_level);
  m.def("ablm", &ablm_command, py::kw_only(), arg("approx") = "ray", arg("rf") = none,
        arg("params") = none, arg("t_max") = none,
        "ABLM V, level and eCCT (`lyapkit ablm`; t_max as zubov's); never conservative. V is "
        "callable; violations "
        "holds every sampled point of {V < c} with dV/dt > 0 as rows (x1, x2, dV/dt).");
}

}  // namespace lyapkit::python
