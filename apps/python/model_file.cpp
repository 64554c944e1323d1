// lyapkit.ModelFile: a model file (SPEC §8) read by symbolic/model/model_file.h — its states,
// parameters, equilibria, right-hand side per stage, and its fault scenario's clearing state
// and fate (solvers/flow/cct.h). zubov, cct, codegen and certify take it as model= (their
// binding files).
#include "symbolic/model/model_file.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "apps/python/result.h"
#include "lib/error.h"
#include "solvers/flow/cct.h"

namespace lyapkit::python {

namespace {

Stage stage_named(const std::string& name) {
  for (Stage s : {Stage::kPreFault, Stage::kFault, Stage::kPostFault})
    if (name == stage_name(s)) return s;
  throw Error("model file: stage must be pre-fault, fault or post-fault, got '" + name + "'");
}

py::dict named_values(const std::vector<NamedValue>& values) {
  py::dict d;
  for (const NamedValue& v : values) d[v.name.c_str()] = v.value;
  return d;
}

// dx/dt at state x in the stage; Error naming the entries x must have.
Eigen::VectorXd rhs_at(const ModelFile& f, const py::object& state, const std::string& stage) {
  const NumberArray x = number_array(state, "model file: rhs: x");
  const System& s = f.stage(stage_named(stage));
  if (x.ndim() != 1 || x.shape(0) != s.dimension())
    throw Error(
        "model file: rhs: state must have " + std::to_string(s.dimension()) + " entries, got " +
        (x.ndim() == 1 ? std::to_string(x.shape(0))
                       : "an array of shape " + py::str(x.attr("shape")).cast<std::string>()));
  Eigen::VectorXd dx(s.dimension());
  s.rhs(Eigen::VectorXd(x.cast<Eigen::VectorXd>()).data(), dx.data());
  return dx;
}

// The scenario's clearing state and fate after a fault of t_c s (the GIL released).
Eigen::VectorXd clearing_state(const ModelFile& f, double t_c, bool no_jump) {
  CctOptions o;
  o.switching_jumps = !no_jump;
  py::gil_scoped_release release;
  return Eigen::VectorXd(clearing_state(f.scenario(), t_c, o));
}

bool stable_after_clearing(const ModelFile& f, double t_c, bool no_jump) {
  CctOptions o;
  o.switching_jumps = !no_jump;
  py::gil_scoped_release release;
  return stable_after_clearing(f.scenario(), t_c, o);
}

}  // namespace

void bind_model_file(py::module_& m) {
  py::class_<ModelFile>(m, "ModelFile", "A model file (SPEC §8) with its stages built.")
      .def_static("load", &ModelFile::load, py::arg("path"),
                  py::arg("overrides") = std::vector<std::string>{},
                  "Reads the file; each override 'KEY=VALUE' sets a parameter (--set).")
      .def_property_readonly("name", &ModelFile::name)
      .def_property_readonly("description", &ModelFile::description)
      .def_property_readonly("dimension", &ModelFile::dimension)
      .def_property_readonly(
          "states",
          [](const ModelFile& f) {
            std::vector<std::string> names;
            for (const StateInfo& s : f.scenario().stage(Stage::kPreFault).states())
              names.push_back(s.name);
            return names;
          })
      .def_property_readonly("has_fault",
                             [](const ModelFile& f) { return f.scenario().has_fault(); })
      .def(
          "parameters",
          [](const ModelFile& f, const std::string& stage) {
            return named_values(f.stage(stage_named(stage)).parameters());
          },
          py::arg("stage") = "pre-fault", "The stage's parameters (after its overrides).")
      .def(
          "derived",
          [](const ModelFile& f, const std::string& stage) {
            return named_values(f.stage(stage_named(stage)).derived());
          },
          py::arg("stage") = "pre-fault", "The stage's [derived] values.")
      .def_property_readonly(
          "pre_fault_equilibrium",
          [](const ModelFile& f) { return Eigen::VectorXd(f.scenario().pre_fault_equilibrium()); })
      .def_property_readonly(
          "post_fault_equilibrium",
          [](const ModelFile& f) { return Eigen::VectorXd(f.scenario().post_fault_equilibrium()); })
      .def("rhs", &rhs_at, py::arg("x"), py::arg("stage") = "post-fault",
           "dx/dt at state x in the stage.")
      .def("clearing_state", &clearing_state, py::arg("t_c"),
           py::arg("no_jump").noconvert() = false,
           "The absolute state just after clearing a fault of t_c s (jumps applied).")
      .def("stable_after_clearing", &stable_after_clearing, py::arg("t_c"),
           py::arg("no_jump").noconvert() = false,
           "Whether the post-fault trajectory after clearing at t_c s settles on the SEP itself.")
      .def("__repr__", [](const ModelFile& f) {
        return "ModelFile(name='" + f.name() + "', states=" + std::to_string(f.dimension()) + ")";
      });
}

}  // namespace lyapkit::python
