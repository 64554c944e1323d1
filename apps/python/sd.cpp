// lyapkit.sd (`lyapkit sd`): the built-in GFL's exact stability domain by TRM, ω_cr and area.
// The GIL is released while computing.
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/domain/domain.h"
#include "solvers/domain/domain_report.h"

namespace lyapkit::python {

namespace {

Result sd_command(const OptionalParams& params, const std::optional<double>& delta_left,
                  const std::optional<double>& delta_right, const std::optional<double>& omega_lo,
                  const std::optional<double>& omega_hi, const std::optional<double>& step,
                  const std::optional<double>& los_tolerance) {
  const GflModel model(params.value_or(Params{}));
  TrmOptions trm_options;
  if (delta_left) trm_options.delta_left = *delta_left;
  if (delta_right) trm_options.delta_right = *delta_right;
  if (omega_lo) trm_options.omega_lo = *omega_lo;
  if (omega_hi) trm_options.omega_hi = *omega_hi;
  OmegaCrOptions omega;
  if (step) omega.step = *step;
  if (los_tolerance) omega.los_tolerance = *los_tolerance;
  std::optional<TracedDomain> traced;
  {
    py::gil_scoped_release release;
    traced.emplace(traced_domain(gfl_scenario(model), trm_options, omega));
  }
  py::dict d = json_dict(to_json(*traced));  // solvers/domain/domain_report.h
  py::list boundary;
  for (const py::handle line : d["boundary"]) boundary.append(table(line, 2));
  d["boundary"] = boundary;
  d["los_fraction"] = table(d["los_fraction"], 2);
  for (const char* bracket : {"omega_cr_bracket", "omega_cr_practical_bracket"})
    d[bracket] = py::tuple(d[bracket]);
  return Result("Sd", d);
}

}  // namespace

void bind_sd(py::module_& m) {
  m.def("sd", &sd_command, py::kw_only(), none("params"), none("delta_left"), none("delta_right"),
        none("omega_lo"), none("omega_hi"), none("step"), none("los_tolerance"),
        "Exact stability domain by TRM, omega_cr and area (`lyapkit sd`); boundary is a list "
        "of (n, 2) arrays of (delta rad, omega rad/s).");
}

}  // namespace lyapkit::python
