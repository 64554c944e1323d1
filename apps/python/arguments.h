// What several bindings read and build alike: keyword arguments whose None means not given,
// the built-in GFL's parameters with `rf`, the built-in's options refused with model=, φ as
// given, the Zubov options of both models, and a result from the library's JSON text (a dict,
// rows of numbers as arrays).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lib/gfl/model.h"
#include "lib/poly/polynomial.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "symbolic/model/model_file.h"

namespace lyapkit::python {

namespace py = pybind11;
using py::arg;

// A keyword argument of a binding whose default None means "not given".
inline py::arg_v none(const char* name) { return arg(name) = py::none(); }

using OptionalParams = std::optional<Params>;

// The model's parameters with a command's `rf` (ohm) applied, checked as the CLI's --rf is.
Params with_rf(const OptionalParams& params, const std::optional<double>& rf, const char* command);

// With model= (a model file), the built-in GFL model's options that were given are refused,
// as the CLI refuses them with --model.
void refuse_gfl_options(const char* command, const ModelFile& model,
                        std::initializer_list<std::pair<const char*, bool>> given);

// The star-shaped part of {V < c} about the SEP (sublevel_boundary) as an (n, 2) array of
// absolute (δ rad, ω rad/s): `region` of zubov and of each ATRM expansion.
py::array_t<double> region_table(const Polynomial& V, double c, double sep_delta, int rays);

// A library to_json text as a dict (Python's json).
py::dict json_dict(const std::string& text);
// A JSON list of rows of `columns` numbers as an (n, columns) float array (n may be 0).
py::array_t<double> table(py::handle rows, int columns);

// The built-in's φ: phi as given, else default_phi(2) = (1, 0, 0.05); throws Error("WHERE: phi
// takes three numbers q0,q1,q2") for another count, as the CLI's --phi.
std::vector<double> gfl_phi(const std::optional<std::vector<double>>& phi, const char* where);

// phi as given, empty for None (the library's default_phi(n)); an empty list is refused, not
// read as that default.
std::vector<double> given_phi(const std::optional<std::vector<double>>& phi, const char* where);

// Zubov options as the CLI reads them (phi: given_phi; rays None: the model's own level search);
// throws Error with the CLI's messages.
ZubovLyapunovOptions zubov_options(int degree, const std::optional<std::vector<double>>& phi,
                                   const std::string& form, const std::string& arithmetic,
                                   const std::optional<int>& rays, const char* where);

}  // namespace lyapkit::python
