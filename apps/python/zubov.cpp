// lyapkit.zubov (`lyapkit zubov`): Zubov's V^(M) of the built-in GFL or of a model file
// (model=), its certified and sampled levels' figures (solvers/methods/zubov_assessment.h); the
// fields are the library's to_json, plus V, its region and the reference sample. The GIL is
// released while computing.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/gfl/gfl_system.h"
#include "lib/stopwatch.h"
#include "solvers/domain/coverage.h"
#include "solvers/flow/ecct.h"
#include "solvers/methods/zubov_assessment.h"
#include "solvers/methods/zubov_report.h"

namespace lyapkit::python {

namespace {

// The reference sample's absolute states, one row each, and whether each settled.
std::pair<py::array_t<double>, py::array_t<bool>> reference_arrays(const DomainSample& reference,
                                                                   int dimension) {
  const auto n = static_cast<py::ssize_t>(dimension);
  const auto count = static_cast<py::ssize_t>(reference.points.size());
  py::array_t<double> points({count, n});
  py::array_t<bool> settled(count);
  auto p = points.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < count; ++k) {
    for (py::ssize_t j = 0; j < n; ++j) p(k, j) = reference.points[static_cast<size_t>(k)][j];
    settled.mutable_at(k) = reference.settled[static_cast<size_t>(k)] != 0;
  }
  return {points, settled};
}

// `zubov --model FILE`: the library's fields (solvers/methods/zubov_report.h), V and the reference
// sample.
Result zubov_model_command(const ModelFile& model, const std::optional<int>& degree,
                           const std::optional<std::vector<double>>& phi, const std::string& form,
                           const std::string& arithmetic, const ZubovAssessmentOptions& ao) {
  const bool provable = ao.prove && model.dimension() <= kMaxCertifyStates;
  const int m =
      degree.value_or(provable ? default_certify_degree(model.dimension()) : ZubovOptions{}.degree);
  const ZubovLyapunovOptions o = zubov_options(m, phi, form, arithmetic, std::nullopt, "zubov");
  std::optional<ZubovModelRun> run;
  {
    py::gil_scoped_release release;
    run.emplace(zubov_model_run(model, o, ao));
  }
  const auto [points, settled] = reference_arrays(run->a.sample, model.dimension());
  py::dict d = json_dict(run->to_json());
  d["V"] = py::cast(run->build.zu.V);  // in x − SEP
  d["reference_points"] = points;
  d["reference_settled"] = settled;
  return Result("ZubovModel", d);
}

Result zubov_command(const ModelFile* file, const std::optional<int>& degree_given,
                     const std::optional<std::vector<double>>& phi_given,
                     const std::optional<double>& rf, const OptionalParams& params,
                     const std::string& form, const std::string& arithmetic,
                     const std::optional<int>& rays, bool uncertified,
                     const std::optional<double>& t_max) {
  if (file)
    refuse_gfl_options(
        "zubov", *file,
        {{"rf", rf.has_value()}, {"params", params.has_value()}, {"rays", rays.has_value()}});
  ZubovAssessmentOptions ao;
  ao.prove = !uncertified;
  ao.ecct = ecct_options(t_max, "zubov");
  if (file) return zubov_model_command(*file, degree_given, phi_given, form, arithmetic, ao);
  const int degree = degree_given.value_or(ZubovLyapunovOptions{}.degree);
  const std::vector<double> phi = gfl_phi(phi_given, "zubov");
  const Params p = with_rf(params, rf, "zubov");
  const ZubovLyapunovOptions o = zubov_options(degree, phi_given, form, arithmetic, rays, "zubov");
  const GflModel model(p);
  o.validate("zubov");
  const FaultScenario scenario = gfl_scenario(model);
  ao.area = o.level;
  std::optional<ZubovLyapunov> build;
  std::optional<ZubovAssessment> a;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    Stopwatch clock;
    ao.exact = exact_domain_area(scenario);
    build.emplace(build_zubov_lyapunov(scenario, o, "zubov"));
    a.emplace(assess_zubov(scenario, *build, ao));
    seconds = clock.seconds();
  }
  // The library's fields (solvers/methods/zubov_assessment.h: certified level and figures,
  // `sampled`).
  py::dict d = json_dict(a->to_json());
  const std::optional<double> c = a->certified ? a->certified->c : std::nullopt;
  d["degree"] = degree;
  d["phi"] = py::make_tuple(build->phi[0], build->phi[1], build->phi[2]);
  d["form"] = form;
  d["arithmetic"] = arithmetic;
  d["zubov_status"] = build->zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned";
  if (form == "w" && c) d["c_v"] = 1.0 - std::exp(-*c);
  const Polynomial& V = build->zu.V;
  d["coefficients"] = coefficient_table(V);
  d["V"] = py::cast(V);
  d["sep_delta"] = model.sep_delta();
  d["region"] =
      c ? py::object(region_table(V, *c, model.sep_delta(), o.level_search(scenario).rays))
        : py::none();
  d["rf_ohm"] = p.Rf_ohm;
  d["trm_area"] = optional_number(ao.exact->area);
  d["seconds"] = seconds;
  return Result("Zubov", d);
}

}  // namespace

void bind_zubov(py::module_& m) {
  using py::arg;
  const py::none none;
  m.def("zubov", &zubov_command, py::kw_only(), arg("model") = none, arg("degree") = none,
        arg("phi") = none, arg("rf") = none, arg("params") = none, arg("form") = "v",
        arg("arithmetic") = "exact", arg("rays") = none, arg("uncertified").noconvert() = false,
        arg("t_max") = none,
        "Zubov V^(M), its certified level c (interval proof) with the region's area, coverage "
        "and eCCT (`lyapkit zubov`; t_max: the longest fault duration searched, s, default 2), "
        "the sampled level's figures in `sampled` (not proved; "
        "uncertified=True skips the proof); region: the certified level's star-shaped boundary "
        "(absolute delta rad, omega rad/s). V is a Polynomial "
        "in shifted coordinates. phi: q0, q1, q2 (default 1, 0, 0.05); rays default 720. With "
        "model=ModelFile (`lyapkit zubov --model FILE`): the n(n+1)/2 phi coefficients "
        "(default x1^2 + 0.05 (x2^2 + ...)), coverage of the simulated reference sample "
        "(reference_points, reference_settled); V is a Polynomial of y = x - sep.");
}

}  // namespace lyapkit::python
