// lyapkit.ablm (`lyapkit ablm`) and lyapkit.AblmFunction: the built-in GFL's ABLM V, its level,
// eCCT and the sampled points where it is not a Lyapunov function. The GIL is released while
// computing.
#include <pybind11/stl.h>

#include <optional>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/stopwatch.h"
#include "solvers/gfl/ablm_report.h"

namespace lyapkit::python {

namespace {

Result ablm_command(const std::string& approx, const std::optional<double>& rf,
                    const OptionalParams& params, const std::optional<double>& t_max) {
  Stopwatch clock;
  const Params p = with_rf(params, rf, "ablm");
  const EcctOptions eo = ecct_options(t_max, "ablm");
  const AblmApproximation approximation = ablm_approximation(approx, "ablm", "approx");
  const GflModel model(p);
  std::optional<AblmResult> r;
  {
    py::gil_scoped_release release;
    r.emplace(ablm(model, approximation, eo));
  }
  py::dict d = json_dict(to_json(*r));  // the library's fields (solvers/gfl/ablm_report.h)
  // Every sample of the origin's part of {V < c} where V̇ > 0: rows (x1 rad, x2 rad/s, V̇).
  const std::vector<LyapunovViolation>& violations = r->violations;
  py::array_t<double> table({static_cast<py::ssize_t>(violations.size()), py::ssize_t{3}});
  auto rows = table.mutable_unchecked<2>();
  for (size_t k = 0; k < violations.size(); ++k) {
    rows(k, 0) = violations[k].x[0];
    rows(k, 1) = violations[k].x[1];
    rows(k, 2) = violations[k].vdot;
  }
  d["violations"] = table;
  d["V"] = py::cast(r->V);
  d["sep_delta"] = model.sep_delta();
  d["seconds"] = clock.seconds();
  return Result("Ablm", d);
}

}  // namespace

void bind_ablm(py::module_& m) {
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
  m.def("ablm", &ablm_command, py::kw_only(), arg("approx") = "ray", none("rf"), none("params"),
        none("t_max"),
        "ABLM V, level and eCCT (`lyapkit ablm`; t_max as zubov's); never conservative. V is "
        "callable; violations "
        "holds every sampled point of {V < c} with dV/dt > 0 as rows (x1, x2, dV/dt).");
}

}  // namespace lyapkit::python
