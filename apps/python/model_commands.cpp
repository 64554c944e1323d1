// The commands on a model file (SPEC §8), `lyapkit COMMAND --model FILE` from Python: what
// zubov, cct, codegen and certify run when given model=ModelFile, each a Result with the CLI's
// --json fields (plus V and the reference sample for zubov). The GIL is released while computing.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "apps/python/interrupt.h"
#include "apps/python/result.h"
#include "lib/error.h"
#include "lib/stopwatch.h"
#include "solvers/cct.h"
#include "solvers/certified_evaluator.h"
#include "solvers/certify_method.h"
#include "solvers/zubov_assessment.h"
#include "solvers/zubov_lyapunov_n.h"
#include "symbolic/evaluator_codegen.h"

namespace lyapkit::python {

namespace {

py::list vector_list(const Eigen::VectorXd& v) {
  py::list l;
  for (double x : v) l.append(x);
  return l;
}

// phi as given, empty for None (the library's default_phi(n)); an empty list is refused, not
// read as that default.
std::vector<double> given_phi(const std::optional<std::vector<double>>& phi, const char* where) {
  if (phi && phi->empty())
    throw Error(fmt::format(
        "{}: phi takes the n(n+1)/2 coefficients of x_i x_j (i <= j), got none (None: the "
        "default)",
        where));
  return phi.value_or(std::vector<double>{});
}

// The options of `zubov --model` / `codegen --model` (phi None: default_phi(n)).
ZubovLyapunovNOptions model_zubov_options(int degree, const std::optional<std::vector<double>>& phi,
                                          const std::string& form, const std::string& arithmetic,
                                          const char* where) {
  if (form != "v" && form != "w")
    throw Error(fmt::format("{}: --form must be v or w, got '{}'", where, form));
  if (arithmetic != "exact" && arithmetic != "double")
    throw Error(fmt::format("{}: arithmetic must be exact or double, got '{}'", where, arithmetic));
  ZubovLyapunovNOptions o;
  o.degree = degree;
  o.phi = given_phi(phi, where);
  o.arithmetic = arithmetic == "double" ? Arithmetic::kDouble : Arithmetic::kExact;
  o.form = form == "w" ? ZubovForm::kW : ZubovForm::kV;
  return o;
}

}  // namespace

Result zubov_model_command(const ModelFile& model, const std::optional<int>& degree,
                           const std::optional<std::vector<double>>& phi, const std::string& form,
                           const std::string& arithmetic, bool uncertified,
                           const std::optional<double>& t_max) {
  ZubovAssessmentNOptions ao;
  ao.ecct = ecct_options(t_max, "zubov");
  const bool provable = !uncertified && model.dimension() <= kMaxCertifyStates;
  const int m = degree.value_or(provable ? default_certify_degree(model) : ZubovSettings{}.degree);
  const ZubovLyapunovNOptions o = model_zubov_options(m, phi, form, arithmetic, "zubov");
  std::optional<ZubovLyapunovN> build;
  std::optional<ZubovAssessmentFile> a;
  double seconds = 0;
  {
    py::gil_scoped_release release;
    Stopwatch clock;
    build.emplace(build_zubov_lyapunov(model, o, "zubov"));
    a.emplace(assess_zubov(model, *build, !uncertified, ao));
    seconds = clock.seconds();
  }
  const DomainSample& reference = a->sampled.reference;
  const auto& states = model.scenario().stage(Stage::kPostFault).states();
  py::list names, units, terms;
  for (const auto& s : states) {
    names.append(s.name);
    units.append(s.unit);
  }
  for (const auto& t : build->zu.V.terms()) terms.append(py::make_tuple(t.alpha, t.value));
  const auto n = static_cast<py::ssize_t>(model.dimension());
  const auto count = static_cast<py::ssize_t>(reference.points.size());
  py::array_t<double> points({count, n});
  py::array_t<bool> settled(count);
  auto p = points.mutable_unchecked<2>();
  for (py::ssize_t k = 0; k < count; ++k) {
    for (py::ssize_t j = 0; j < n; ++j) p(k, j) = reference.points[static_cast<size_t>(k)][j];
    settled.mutable_at(k) = reference.settled[static_cast<size_t>(k)] != 0;
  }
  // The library's fields (solvers/zubov_assessment.h), then the model's and V's.
  py::dict d = py::module_::import("json").attr("loads")(to_json(*a, model, build->level));
  d["model"] = model.name();
  d["states"] = names;
  d["units"] = units;
  d["sep"] = vector_list(model.scenario().post_fault_equilibrium());
  d["degree"] = m;
  d["phi"] = build->phi;
  d["form"] = form;
  d["arithmetic"] = arithmetic;
  d["zubov_status"] = build->zu.status == ZubovStatus::kOk ? "ok" : "ill-conditioned";
  d["coefficients"] = terms;
  d["V"] = py::cast(build->zu.V);  // in x − SEP
  d["reference_points"] = points;  // the sample's absolute states, one row each
  d["reference_settled"] = settled;
  d["seconds"] = seconds;
  return Result("ZubovModel", d);
}

Result cct_model_command(const ModelFile& model, bool no_jump, double tolerance, double t_max) {
  CctOptions options;
  options.switching_jumps = !no_jump;
  options.tolerance = tolerance;
  options.t_max = t_max;
  options.validate();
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

// `codegen --method zubov --model FILE`: the header for the model's states, as text (also
// written to `out` when given).
std::string codegen_model_command(const ModelFile& model, const std::optional<int>& degree,
                                  const std::optional<std::vector<double>>& phi,
                                  const std::string& lang, const std::string& precision,
                                  const std::string& name, const std::string& arithmetic,
                                  const std::optional<std::string>& out, bool uncertified) {
  const CodegenOptions options = codegen_options(lang, precision, "horner2");
  validate_evaluator_name(name);
  if (!uncertified && model.dimension() > kMaxCertifyStates)
    throw Error(fmt::format(
        "codegen: model {} has {} states; the interval proof covers n <= {}, so there is no "
        "certified header (uncertified writes the sampled one, not proved)",
        model.name(), model.dimension(), kMaxCertifyStates));
  const int m =
      degree.value_or(uncertified ? ZubovSettings{}.degree : default_certify_degree(model));
  const ZubovLyapunovNOptions o = model_zubov_options(m, phi, "v", arithmetic, "codegen");
  std::optional<EvaluatorSpecN> spec;
  {
    py::gil_scoped_release release;
    spec.emplace(zubov_evaluator_spec(model, build_zubov_lyapunov(model, o, "codegen"), o));
    if (!uncertified) certify_evaluator(model, *spec);
  }
  spec->name = name;
  if (out) write_evaluator(*out, *spec, options);
  return generate_evaluator(*spec, options);
}

// `certify --model FILE`: Zubov's V^(M) of the model and its certificate; the fields are the
// CLI's --json object (model, states, units, degree, then to_json of the certificate) and V.
Result certify_model_command(const ModelFile& model, const std::string& method, int degree,
                             const std::optional<std::vector<double>>& phi,
                             const std::optional<double>& level, bool search,
                             const std::optional<double>& t_max) {
  CertifyOptions o;
  o.level = level;
  o.search = search;
  o.ecct = ecct_options(t_max, "certify");
  ZubovLyapunovNOptions zo;
  zo.degree = degree;
  zo.phi = given_phi(phi, "certify");
  std::optional<CertifiedCandidateN> c;
  run_interruptible([&](const std::function<bool()>& should_stop) {
    o.should_stop = should_stop;
    c.emplace(certify_method(model, method, zo, o));
  });
  py::list names, units;
  for (const auto& s : model.stage(Stage::kPostFault).states()) {
    names.append(s.name);
    units.append(s.unit);
  }
  py::dict fields = py::module_::import("json").attr("loads")(to_json(c->result));
  fields["method"] = c->method;
  fields["candidate"] = c->note;
  fields["model"] = model.name();
  fields["states"] = names;
  fields["units"] = units;
  fields["degree"] = degree;
  fields["V"] = py::cast(c->V);  // in y = x − SEP
  return {"certify", fields};
}

}  // namespace lyapkit::python
