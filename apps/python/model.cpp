// lyapkit.model (`lyapkit model`): the built-in GFL's stages, equilibria and SCR.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/gfl/paper_reference.h"

namespace lyapkit::python {

namespace {

py::dict stage_dict(const StageModel& s) {
  py::dict d;
  d["Zl_eff"] = pair(s.Zl_eff.real(), s.Zl_eff.imag());
  d["Zeq1"] = s.Zeq1;
  d["theta1"] = s.theta1;
  d["Zeq2"] = s.Zeq2;
  d["theta2"] = s.theta2;
  d["Pm"] = s.Pm;
  d["Pe"] = s.Pe;
  d["D"] = s.D;
  d["sep"] = s.has_equilibrium() ? py::object(pair(*s.sep_delta(), 0.0)) : py::none();
  d["uep"] = s.has_equilibrium() ? py::object(pair(*s.uep_delta(), 0.0)) : py::none();
  return d;
}

Result model_command(const OptionalParams& params) {
  const GflModel model(params.value_or(Params{}));
  const StageModel& normal = model.stage(Stage::kPreFault);
  py::dict d = stage_dict(normal);
  py::dict stages;
  stages["pre-fault"] = stage_dict(normal);
  stages["fault"] = stage_dict(model.stage(Stage::kFault));
  stages["post-fault"] = stage_dict(model.stage(Stage::kPostFault));
  d["stages"] = stages;
  d["scr"] = scr(model);
  d["scr_definition"] = kScrDefinition;
  const auto label = paper::scr_label(model.params());
  d["scr_paper_label"] = label ? py::object(py::float_(*label)) : py::none();
  d["inception_jump"] = model.fault_start()[1];
  d["params"] = py::cast(model.params()).attr("to_dict")();
  return Result("Model", d);
}

}  // namespace

void bind_model(py::module_& m) {
  using py::arg;
  const py::none none;
  m.def("model", &model_command, arg("params") = none,
        "Stages, equilibria and SCR of the GFL model (`lyapkit model`).");
}

}  // namespace lyapkit::python
