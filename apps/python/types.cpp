// The module's value types: Result, Polynomial (a V of n states callable on NumPy arrays), Params,
// and lyapkit.Error (a ValueError carrying lyapkit::Error's message, or another library
// exception's).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "apps/python/result.h"
#include "lib/error.h"
#include "lib/gfl/params.h"
#include "lib/poly/polynomial.h"

namespace lyapkit::python {

py::object Result::get(const std::string& name) const {
  if (fields_.contains(name)) return fields_[name.c_str()];
  std::string known;
  for (const auto& item : fields_)
    known += (known.empty() ? "" : ", ") + py::str(item.first).cast<std::string>();
  throw py::attribute_error(kind_ + " result has no field '" + name + "' (fields: " + known + ")");
}

std::string Result::repr() const {
  return kind_ + "Result(" + py::repr(fields_).cast<std::string>() + ")";
}

py::object optional_number(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

py::array_t<double> coefficient_table(const Polynomial& V) {
  const auto terms = V.terms();
  const py::ssize_t n = V.dimension();
  py::array_t<double> out({static_cast<py::ssize_t>(terms.size()), n + 1});
  auto a = out.mutable_unchecked<2>();
  for (size_t k = 0; k < terms.size(); ++k) {
    for (py::ssize_t j = 0; j < n; ++j) a(k, j) = terms[k].alpha[j];
    a(k, n) = terms[k].value;
  }
  return out;
}

py::array_t<double> point_table(const std::vector<Eigen::Vector2d>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (size_t k = 0; k < points.size(); ++k) {
    a(k, 0) = points[k][0];
    a(k, 1) = points[k][1];
  }
  return out;
}

NumberArray number_array(const py::object& x, const std::string& what) {
  const py::array a = py::array::ensure(x);  // no dtype asked: None stays an object
  if (!a || std::string("biuf").find(a.dtype().kind()) == std::string::npos)
    throw py::type_error(
        what + " must be a number or an array of numbers, got " +
        (x.is_none() ? std::string("None")
                     : Py_TYPE(x.ptr())->tp_name +
                           (a ? " of dtype " + py::str(a.dtype()).cast<std::string>() : "")));
  return NumberArray::ensure(a);
}

std::pair<NumberArray, NumberArray> point_arrays(const py::object& x1, const py::object& x2,
                                                 const std::string& what) {
  NumberArray a = number_array(x1, what + ": x1"), b = number_array(x2, what + ": x2");
  py::module_::import("numpy").attr("broadcast_shapes")(a.attr("shape"), b.attr("shape"));
  return {std::move(a), std::move(b)};
}

namespace {

// A parameter value as Params::set reads it: text as given (the --set grammar), a number by
// its shortest round-trip decimal text, so that the double is exactly the one given.
std::string value_text(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::bool_>(value) || !PyNumber_Check(value.ptr()))
    return py::repr(value).cast<std::string>();  // refused by Params::set, naming the key
  return py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
}

py::dict params_dict(const Params& p) {
  py::dict d;
  for (const ParamInfo& info : param_table()) d[info.key] = p.*info.member;
  return d;
}

void bind_params(py::module_& m) {
  auto cls = py::class_<Params>(m, "Params",
                                "System parameters of SPEC §1 (Table VI defaults); keys as in "
                                "--set: Xc Rc Xg Rg Rl Xl Ug Ki Kp Ic phi_I Rf_ohm.");
  cls.def(py::init([](const py::kwargs& overrides) {
            Params p;
            for (const auto& item : overrides)
              p.set(item.first.cast<std::string>(), value_text(item.second));
            return p;
          }),
          "Params(**overrides), e.g. Params(Xc=0.24)")
      .def(
          "set",
          [](Params& p, const std::string& key, const py::object& value) -> Params& {
            p.set(key, value_text(value));
            return p;
          },
          py::arg("key"), py::arg("value"), py::return_value_policy::reference_internal,
          "Sets one parameter as --set KEY=VALUE does; returns self.")
      .def_static(
          "from_toml",
          [](const std::string& path) {
            Params p;
            p.load_toml(path);
            return p;
          },
          py::arg("path"), "Table VI defaults, then the file's KEY = number pairs (--config).")
      .def("validate", &Params::validate)
      .def("to_dict", &params_dict)
      .def("__repr__", [](const Params& p) {
        return "Params(" + py::repr(params_dict(p)).cast<std::string>() + ")";
      });
  for (const ParamInfo& info : param_table()) {
    const std::string key = info.key;
    cls.def_property(
        info.key, [member = info.member](const Params& p) { return p.*member; },
        [key](Params& p, const py::object& value) { p.set(key, value_text(value)); },
        (std::string(info.meaning) + ", " + info.unit).c_str());
  }
}

// The calls that take (x1, x2) throw Error unless V has 2 states.
void require_two_states(const Polynomial& V) {
  if (V.dimension() != 2)
    throw Error("Polynomial: (x1, x2) are the states of a 2-state V; this V has " +
                std::to_string(V.dimension()) + " states: pass one array y");
}

void bind_polynomial(py::module_& m) {
  py::class_<Polynomial>(m, "Polynomial",
                         "A polynomial V(y) of n states in shifted coordinates y = x - sep (the "
                         "post-fault SEP): for the built-in GFL x1 = delta - delta_s (rad), "
                         "x2 = omega (rad/s).")
      .def_property_readonly("dimension", &Polynomial::dimension)
      .def_property_readonly("degree", &Polynomial::degree)
      .def_property_readonly("coefficients", &coefficient_table,
                             "(terms, n + 1) array of rows (exponents..., value): value "
                             "y1^a1 ... yn^an, by total degree")
      .def(
          "__call__",
          [](const Polynomial& V, const py::object& states) {
            const auto y = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
                number_array(states, "Polynomial: y"));
            const py::ssize_t n = V.dimension();
            if (y.ndim() < 1 || y.shape(y.ndim() - 1) != n)
              throw Error("Polynomial: y must have " + std::to_string(n) +
                          " entries along its last axis");
            py::array_t<double> out(std::vector<py::ssize_t>(y.shape(), y.shape() + y.ndim() - 1));
            const double* in = y.data();
            double* v = out.mutable_data();
            for (py::ssize_t k = 0; k < out.size(); ++k)
              v[k] = V.value(Eigen::Map<const Eigen::VectorXd>(in + k * n, n));
            return out;
          },
          py::arg("y"), "V at y, an array whose last axis holds the n states (C++)")
      .def(
          "__call__",
          [](Polynomial& V, const py::object& x1, const py::object& x2) {
            require_two_states(V);
            // Non-const: pybind11 2.10's vectorize cannot pass a const reference through.
            static auto value = py::vectorize([](Polynomial& V, double x1, double x2) {
              return V.value(Eigen::Vector2d(x1, x2));
            });
            const auto [a, b] = point_arrays(x1, x2, "Polynomial");
            return value(V, a, b);
          },
          py::arg("x1"), py::arg("x2"),
          "V at (x1, x2) of a 2-state V; broadcasts over NumPy arrays (C++)")
      .def(
          "gradient", [](const Polynomial& V, const Eigen::VectorXd& y) { return V.gradient(y); },
          py::arg("y"), "(dV/dy1, ..., dV/dyn) at one point y of n states")
      .def(
          "gradient",
          [](const Polynomial& V, double x1, double x2) {
            require_two_states(V);
            const Eigen::VectorXd g = V.gradient(Eigen::Vector2d(x1, x2));
            return py::make_tuple(g[0], g[1]);
          },
          py::arg("x1"), py::arg("x2"), "(dV/dx1, dV/dx2) at one point of a 2-state V")
      .def("__repr__", [](const Polynomial& V) {
        return "Polynomial(states=" + std::to_string(V.dimension()) +
               ", degree=" + std::to_string(V.degree()) +
               ", terms=" + std::to_string(V.terms().size()) + ")";
      });
}

}  // namespace

void bind_types(py::module_& m) {
  static py::handle error_type = py::register_exception<Error>(m, "Error", PyExc_ValueError);
  // Every other exception of the library (GiNaC's and CLN's too: "floating point underflow")
  // is a lyapkit.Error as well, with the CLI's words; pybind11's own (TypeError, ...) and
  // MemoryError stay what they are. Tried before the translators registered earlier.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      PyErr_SetString(error_type.ptr(), (std::string("unexpected error: ") + e.what()).c_str());
    }
  });
  py::class_<Result>(m, "Result", "A command's result: one attribute per --json field.")
      .def("__getattr__", &Result::get)
      .def("to_dict", &Result::to_dict)
      .def("__repr__", &Result::repr);
  bind_params(m);
  bind_polynomial(m);
}

}  // namespace lyapkit::python
