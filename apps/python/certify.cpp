// lyapkit.certify (`lyapkit certify`): the interval proof of a Zubov or ATRM region of the
// built-in GFL, or of Zubov's V^(M) of a model file (model=); the fields are the library's
// to_json of the certificate and the candidate. The GIL is released while computing.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/interrupt.h"
#include "apps/python/result.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/methods/certify_method.h"

namespace lyapkit::python {

namespace {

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
  ZubovLyapunovOptions zo;
  zo.degree = degree;
  zo.phi = given_phi(phi, "certify");
  std::optional<CertifiedCandidate> c;
  run_interruptible([&](const std::function<bool()>& should_stop) {
    o.should_stop = should_stop;
    c.emplace(certify_method(model.scenario(), method, zo, {}, o, model.name()));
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

// `lyapkit certify`: the candidate (Zubov or ATRM, as the CLI builds it) and its certificate;
// the fields are the CLI's --json object (solvers/certify/certify.h to_json, parsed by Python's
// json). With model= (`certify --model FILE`): Zubov's V^(M) of the model file
// (certify_model_command).
Result certify_command(const ModelFile* file, const std::string& method,
                       const std::optional<int>& degree,
                       const std::optional<std::vector<double>>& phi_given,
                       const std::optional<std::vector<double>>& v0,
                       const std::optional<double>& k0,
                       const std::optional<std::vector<int>>& degrees,
                       const std::optional<double>& level, const std::optional<double>& rf,
                       const OptionalParams& params, bool search,
                       const std::optional<double>& t_max) {
  if (file) {
    refuse_gfl_options("certify", *file,
                       {{"rf", rf.has_value()},
                        {"params", params.has_value()},
                        {"v0", v0.has_value()},
                        {"k0", k0.has_value()},
                        {"degrees", degrees.has_value()}});
    return certify_model_command(*file, method,
                                 degree.value_or(default_certify_degree(file->dimension())),
                                 phi_given, level, search, t_max);
  }
  const std::vector<double> phi = gfl_phi(phi_given, "certify");
  const Params p = with_rf(params, rf, "certify");
  CertifyOptions o;
  o.level = level;
  o.search = search;
  o.ecct = ecct_options(t_max, "certify");
  ZubovLyapunovOptions zo;
  zo.degree = degree.value_or(zo.degree);
  zo.phi = phi_given.value_or(std::vector<double>{});  // empty: default_phi(2)
  AtrmOptions ao;
  ao.v0 = v0;
  ao.k0 = k0;
  // An empty list is a bad value here, not the library's "the model's default" (degrees=None).
  if (degrees && degrees->empty()) throw Error("certify: degrees needs at least one degree");
  if (degrees) ao.degrees = *degrees;
  std::optional<CertifiedCandidate> c;
  run_interruptible([&](const std::function<bool()>& should_stop) {
    o.should_stop = should_stop;
    c.emplace(certify_method(gfl_scenario(GflModel(p)), method, zo, ao, o));
  });
  py::dict fields = py::module_::import("json").attr("loads")(to_json(c->result));
  fields["method"] = c->method;
  fields["candidate"] = c->note;
  fields["rf_ohm"] = p.Rf_ohm;
  fields["V"] = py::cast(c->V);  // the built-in's V(delta, omega)
  return {"certify", fields};
}

}  // namespace

void bind_certify(py::module_& m) {
  using py::arg;
  const py::none none;
  m.def("certify", &certify_command, py::kw_only(), arg("model") = none, arg("method") = "zubov",
        arg("degree") = none, arg("phi") = none, arg("v0") = none, arg("k0") = none,
        arg("degrees") = none, arg("level") = none, arg("rf") = none, arg("params") = none,
        arg("search").noconvert() = true, arg("t_max") = none,
        "Interval (Arb) proof of {x in B : V <= c} and the largest certified level "
        "(`lyapkit certify`; search=False is --no-search; t_max as zubov's, for the eCCT): "
        "decision 'certified', 'refuted' (with "
        "counterexample, at c_refuted) or 'not decided' (c_not_decided, not_decided: where and "
        "why). degree default 16; phi: q0, q1, q2 "
        "(default 1, 0, 0.05). "
        "With model=ModelFile (`certify --model FILE`, n <= 3 states, method zubov): Zubov's "
        "V^(M) of the model (degree default 16 for 2 states, 6 for 3) with its n(n+1)/2 phi "
        "coefficients, proved with the model's own dynamics; V is a Polynomial of y = x - sep.");
}

}  // namespace lyapkit::python
