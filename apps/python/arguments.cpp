#include "apps/python/arguments.h"

#include <fmt/format.h>

#include "apps/python/result.h"
#include "lib/error.h"
#include "lib/units.h"
#include "solvers/level/critical_level.h"
#include "solvers/option_words.h"

namespace lyapkit::python {

Params with_rf(const OptionalParams& params, const std::optional<double>& rf, const char* command) {
  Params p = params.value_or(Params{});
  if (rf) {
    check_param_range(param_info("Rf_ohm", command), *rf, fmt::format("{}: rf", command));
    p.Rf_ohm = *rf;
  }
  return p;
}

void refuse_gfl_options(const char* command, const ModelFile& model,
                        std::initializer_list<std::pair<const char*, bool>> given) {
  for (const auto& [name, is_given] : given)
    if (is_given)
      throw Error(fmt::format(
          "{}: {} is an option of the built-in GFL model, not of model {} (set its parameters "
          "with ModelFile.load(path, ['KEY=VALUE']))",
          command, name, model.name()));
}

py::array_t<double> region_table(const Polynomial& V, double c, double sep_delta, int rays) {
  CriticalLevelOptions lo;
  lo.rays = rays;
  std::vector<Eigen::Vector2d> boundary = sublevel_boundary(V, c, lo);
  for (Eigen::Vector2d& x : boundary) x[0] += sep_delta;
  return point_table(boundary);
}

py::dict json_dict(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

py::array_t<double> table(py::handle rows, int columns) {
  return py::module_::import("numpy").attr("asarray")(rows, "float").attr("reshape")(-1, columns);
}

std::vector<double> gfl_phi(const std::optional<std::vector<double>>& phi, const char* where) {
  if (phi && phi->size() != 3)
    throw Error(fmt::format("{}: phi takes three numbers q0,q1,q2", where));
  return phi.value_or(default_phi(2));
}

std::vector<double> given_phi(const std::optional<std::vector<double>>& phi, const char* where) {
  if (phi && phi->empty())
    throw Error(fmt::format(
        "{}: phi takes the n(n+1)/2 coefficients of x_i x_j (i <= j), got none (None: the "
        "default)",
        where));
  return phi.value_or(std::vector<double>{});
}

ZubovLyapunovOptions zubov_options(int degree, const std::optional<std::vector<double>>& phi,
                                   const std::string& form, const std::string& arithmetic,
                                   const std::optional<int>& rays, const char* where) {
  ZubovLyapunovOptions o;
  o.form = zubov_form(form, where, "form");
  o.arithmetic = zubov_arithmetic(arithmetic, where, "arithmetic");
  o.degree = degree;
  o.phi = given_phi(phi, where);
  if (rays) o.level = CriticalLevelOptions::box_rays(*rays);
  return o;
}

}  // namespace lyapkit::python
