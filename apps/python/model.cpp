// lyapkit.model (`lyapkit model`): the built-in GFL's stages, equilibria and SCR.
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "solvers/model_report.h"

namespace lyapkit::python {

namespace {

// The library's fields (solvers/model_report.h), sep_eigenvalues included.
Result model_command(const OptionalParams& params) {
  return Result("Model", json_dict(to_json(GflModel(params.value_or(Params{})))));
}

}  // namespace

void bind_model(py::module_& m) {
  m.def("model", &model_command, none("params"),
        "Stages, equilibria and SCR of the GFL model (`lyapkit model`).");
}

}  // namespace lyapkit::python
