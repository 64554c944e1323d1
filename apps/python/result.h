// What the Python module hands back: a result object with one attribute per field and
// to_dict(), the field names being those of the CLI's --json object (SPEC §7).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lib/poly/polynomial.h"
#include "solvers/emit/evaluator_codegen.h"
#include "symbolic/model/model_file.h"

namespace lyapkit::python {

namespace py = pybind11;

// A command's result: read-only attributes backed by a dict (r.cct == r.to_dict()["cct"]).
class Result {
 public:
  Result(std::string kind, py::dict fields) : kind_(std::move(kind)), fields_(std::move(fields)) {}
  // The field `name`; throws AttributeError naming it and the fields there are.
  py::object get(const std::string& name) const;
  // A shallow copy of the fields.
  py::dict to_dict() const { return py::dict(fields_); }
  std::string repr() const;

 private:
  std::string kind_;
  py::dict fields_;
};

// A number or None.
py::object optional_number(const std::optional<double>& v);
// `coefficients` as a (terms, n + 1) float array of rows (exponents..., value); for the
// built-in's V the (i, j, value) rows of SPEC §7.
py::array_t<double> coefficient_table(const Polynomial& V);
// Points (δ, ω) as an (n, 2) float array.
py::array_t<double> point_table(const std::vector<Eigen::Vector2d>& points);

// `x` as a float array (a number as a 0-d one) for a function of arrays of numbers; TypeError
// naming `what` for None, text or other objects, which NumPy's own conversion reads as NaN.
using NumberArray = py::array_t<double, py::array::forcecast>;
NumberArray number_array(const py::object& x, const std::string& what);
// x1 and x2 of a vectorized V(x1, x2), each by number_array; ValueError (NumPy's) unless their
// shapes broadcast to one.
std::pair<NumberArray, NumberArray> point_arrays(const py::object& x1, const py::object& x2,
                                                 const std::string& what);

// Registers Result, Polynomial, Params and lyapkit.Error on the module, and the
// translation of every library exception to lyapkit.Error.
void bind_types(py::module_& m);
// Registers the commands, one binding file each: model, cct, sd, zubov, ablm (and
// AblmFunction), codegen, atrm, certify, simulate (zubov, cct, codegen and certify also on a
// model file, model=).
void bind_model(py::module_& m);
void bind_cct(py::module_& m);
void bind_sd(py::module_& m);
void bind_zubov(py::module_& m);
void bind_ablm(py::module_& m);
void bind_codegen(py::module_& m);
void bind_atrm(py::module_& m);
void bind_certify(py::module_& m);
void bind_simulate(py::module_& m);
// Registers ModelFile (symbolic/model/model_file.h).
void bind_model_file(py::module_& m);

}  // namespace lyapkit::python
