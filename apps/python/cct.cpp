// lyapkit.cct (`lyapkit cct`): the real CCT by simulation of the built-in GFL or of a model
// file's fault scenario (model=). The GIL is released while computing.
#include "solvers/flow/cct.h"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/gfl/gfl_system.h"
#include "lib/gfl/paper_reference.h"
#include "lib/stopwatch.h"

namespace lyapkit::python {

namespace {

// `cct --model FILE`.
Result cct_model_command(const ModelFile& model, bool no_jump, double tolerance, double t_max) {
  CctOptions options;
  options.switching_jumps = !no_jump;
  options.tolerance = tolerance;
  options.t_max = t_max;
  options.validate("cct");
  CctResult r;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    Stopwatch clock;
    r = real_cct(model.scenario(), options);
    seconds = clock.seconds();
  }
  py::dict d;
  d["model"] = model.name();
  d["source"] = model.source();
  d["states"] = model.dimension();
  d["cct"] = optional_number(r.cct);
  d["bracket"] =
      py::make_tuple(r.stable_tc, r.cct ? py::object(py::float_(r.unstable_tc)) : py::none());
  d["switching_jumps"] = options.switching_jumps && model.scenario().has_jump();
  d["simulations"] = r.simulations;
  d["message"] = r.message;
  d["seconds"] = seconds;
  return Result("CctModel", d);
}

Result cct_command(const ModelFile* file, const std::optional<double>& rf,
                   const OptionalParams& params, bool no_jump, double tolerance, double t_max) {
  if (file) {
    refuse_gfl_options("cct", *file, {{"rf", rf.has_value()}, {"params", params.has_value()}});
    return cct_model_command(*file, no_jump, tolerance, t_max);
  }
  const Params p = with_rf(params, rf, "cct");
  CctOptions options;
  options.switching_jumps = !no_jump;
  options.tolerance = tolerance;
  options.t_max = t_max;
  options.validate("cct");
  const GflModel model(p);
  CctResult r;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    Stopwatch clock;
    r = real_cct(gfl_scenario(model), options);
    seconds = clock.seconds();
  }
  py::dict d;
  d["rf_ohm"] = p.Rf_ohm;
  d["cct"] = optional_number(r.cct);
  d["bracket"] =
      py::make_tuple(r.stable_tc, r.cct ? py::object(py::float_(r.unstable_tc)) : py::none());
  d["switching_jumps"] = options.switching_jumps;
  d["simulations"] = r.simulations;
  d["message"] = r.message;
  d["seconds"] = seconds;
  const int k = paper::fault_index(p.Rf_ohm);
  if (k >= 0 && paper::is_table_vi(p) && options.switching_jumps)
    d["paper_cct"] = paper::kRealCct[static_cast<size_t>(k)];
  return Result("Cct", d);
}

}  // namespace

void bind_cct(py::module_& m) {
  using py::arg;
  const py::none none;
  m.def("cct", &cct_command, py::kw_only(), arg("model") = none, arg("rf") = none,
        arg("params") = none, arg("no_jump").noconvert() = false,
        arg("tolerance") = CctOptions{}.tolerance, arg("t_max") = CctOptions{}.t_max,
        "Real CCT by simulation, s (`lyapkit cct --rf OHM`); rf in ohm, default params.Rf_ohm. "
        "With model=ModelFile: that model's fault scenario (`lyapkit cct --model FILE`).");
}

}  // namespace lyapkit::python
