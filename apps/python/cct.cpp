// lyapkit.cct (`lyapkit cct`): the real CCT by simulation of the built-in GFL or of a model
// file's fault scenario (model=). The GIL is released while computing.
#include "solvers/flow/cct.h"

#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/flow/cct_report.h"

namespace lyapkit::python {

namespace {

// One case of the CLI's CctReport: the built-in at `rf` (Table II's value beside it where
// known) or, with `file`, the model file's fault scenario (`cct --model FILE`); its JSON as the
// result, bracket a tuple.
Result cct_command(const ModelFile* file, const std::optional<double>& rf,
                   const OptionalParams& params, bool no_jump, double tolerance, double t_max) {
  if (file)
    refuse_gfl_options("cct", *file, {{"rf", rf.has_value()}, {"params", params.has_value()}});
  const Params p = file ? Params{} : with_rf(params, rf, "cct");
  CctOptions options;
  options.switching_jumps = !no_jump;
  options.tolerance = tolerance;
  options.t_max = t_max;
  options.validate("cct");
  CctReport report;
  report.switching_jumps = options.switching_jumps;
  report.tolerance = options.tolerance;
  if (file)
    report.model =
        CctModelFile{file->name(), file->source(), file->dimension(), file->scenario().has_jump()};
  report.cases.push_back(file ? CctCase{} : gfl_cct_case(p, options));
  const FaultScenario scenario = file ? file->scenario() : gfl_scenario(GflModel(p));
  {
    py::gil_scoped_release release;
    report.cases[0].result = real_cct(scenario, options);
  }
  py::dict d = json_dict(report.to_json());  // solvers/flow/cct_report.h
  d["bracket"] = py::tuple(d["bracket"]);
  return Result(file ? "CctModel" : "Cct", d);
}

}  // namespace

void bind_cct(py::module_& m) {
  m.def("cct", &cct_command, py::kw_only(), none("model"), none("rf"), none("params"),
        arg("no_jump").noconvert() = false, arg("tolerance") = CctOptions{}.tolerance,
        arg("t_max") = CctOptions{}.t_max,
        "Real CCT by simulation, s (`lyapkit cct --rf OHM`); rf in ohm, default params.Rf_ohm. "
        "With model=ModelFile: that model's fault scenario (`lyapkit cct --model FILE`).");
}

}  // namespace lyapkit::python
