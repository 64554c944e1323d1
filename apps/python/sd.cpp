// lyapkit.sd (`lyapkit sd`): the built-in GFL's exact stability domain by TRM, ω_cr and area.
// The GIL is released while computing.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/stopwatch.h"
#include "lib/units.h"
#include "solvers/domain/omega_cr.h"
#include "solvers/domain/trm.h"

namespace lyapkit::python {

namespace {

// The domain's sep, box, boundary (one (n, 2) array per branch) and boundary_curves.
py::dict domain_fields(const StabilityDomain& domain) {
  py::list boundary, curves;
  for (const ManifoldBranch& b : domain.boundary()) {
    boundary.append(point_table(b.points));
    py::dict c;
    c["uep"] = pair(domain.uep_delta() + 2 * kPi * b.uep_shift, 0.0);
    c["side"] = b.side;
    c["end"] = branch_end_name(b.end);
    c["points"] = b.points.size();
    curves.append(c);
  }
  const Box& box = domain.box();
  py::dict box_dict;
  box_dict["delta"] = pair(box.delta_lo, box.delta_hi);
  box_dict["omega"] = pair(box.omega_lo, box.omega_hi);
  py::dict d;
  d["sep"] = pair(domain.sep_delta(), 0.0);
  d["box"] = box_dict;
  d["boundary"] = boundary;
  d["boundary_curves"] = curves;
  return d;
}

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
  trm_options.validate("trm");
  omega.validate("omega_cr");
  omega.check_scan_lines("omega_cr", trm_options.omega_lo, trm_options.omega_hi);
  std::optional<StabilityDomain> domain;
  OmegaCrResult cr;
  double area = 0, trm_seconds = 0, seconds = 0;
  {
    py::gil_scoped_release release;
    Stopwatch clock;
    domain.emplace(trm(model, trm_options));
    trm_seconds = clock.seconds();
    area = domain->area();
    cr = omega_cr(*domain, omega);
    seconds = clock.seconds();
  }
  std::vector<Eigen::Vector2d> los;
  for (const LineLos& l : cr.lines) los.emplace_back(l.omega, l.fraction);
  py::dict d = domain_fields(*domain);
  d["omega_cr"] = optional_number(cr.strict);
  d["omega_cr_bracket"] =
      py::make_tuple(optional_number(cr.strict_bracket[0]), optional_number(cr.strict_bracket[1]));
  d["omega_cr_practical"] = optional_number(cr.practical);
  d["omega_cr_practical_bracket"] = py::make_tuple(optional_number(cr.practical_bracket[0]),
                                                   optional_number(cr.practical_bracket[1]));
  d["los_tolerance"] = omega.los_tolerance;
  d["los_fraction"] = point_table(los);
  d["simulations"] = cr.simulations;
  // The library's thin_los_arcs, thin_los_width, thin_los_note and omega_cr_note (as the CLI's).
  d.attr("update")(py::module_::import("json").attr("loads")(thin_los_json(cr, omega)));
  d["area"] = area;
  d["trm_seconds"] = trm_seconds;
  d["seconds"] = seconds;
  return Result("Sd", d);
}

}  // namespace

void bind_sd(py::module_& m) {
  using py::arg;
  const py::none none;
  m.def("sd", &sd_command, py::kw_only(), arg("params") = none, arg("delta_left") = none,
        arg("delta_right") = none, arg("omega_lo") = none, arg("omega_hi") = none,
        arg("step") = none, arg("los_tolerance") = none,
        "Exact stability domain by TRM, omega_cr and area (`lyapkit sd`); boundary is a list "
        "of (n, 2) arrays of (delta rad, omega rad/s).");
}

}  // namespace lyapkit::python
