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

// The candidate of `run(options)` (certify_method) with the proof options of `certify` (level,
// search, t_max), interruptible; the fields are to_json of its certificate, its method and note.
template <class Run>
std::pair<CertifiedCandidate, py::dict> certified(const std::optional<double>& level, bool search,
                                                  const std::optional<double>& t_max,
                                                  const Run& run) {
  CertifyOptions o;
  o.level = level;
  o.search = search;
  o.ecct = ecct_options(t_max, "certify");
  std::optional<CertifiedCandidate> c;
  run_interruptible([&](const std::function<bool()>& should_stop) {
    o.should_stop = should_stop;
    c.emplace(run(o));
  });
  py::dict fields = json_dict(to_json(c->result));
  fields["method"] = c->method;
  fields["candidate"] = c->note;
  return {std::move(*c), fields};
}

// `lyapkit certify`: the candidate (Zubov or ATRM, as the CLI builds it) and its certificate;
// the fields are the CLI's --json object (solvers/certify/certify.h to_json, parsed by Python's
// json) and V. With model= (`certify --model FILE`): Zubov's V^(M) of the model file, with the
// model's name, states, units and degree, and V in y = x − SEP.
Result certify_command(const ModelFile* file, const std::string& method,
                       const std::optional<int>& degree,
                       const std::optional<std::vector<double>>& phi_given,
                       const std::optional<std::vector<double>>& v0,
                       const std::optional<double>& k0,
                       const std::optional<std::vector<int>>& degrees,
                       const std::optional<double>& level, const std::optional<double>& rf,
                       const OptionalParams& params, bool search,
                       const std::optional<double>& t_max) {
  ZubovLyapunovOptions zo;
  if (file) {
    refuse_gfl_options("certify", *file,
                       {{"rf", rf.has_value()},
                        {"params", params.has_value()},
                        {"v0", v0.has_value()},
                        {"k0", k0.has_value()},
                        {"degrees", degrees.has_value()}});
    zo.degree = degree.value_or(default_certify_degree(file->dimension()));
    zo.phi = given_phi(phi_given, "certify");
    auto [c, fields] = certified(level, search, t_max, [&](const CertifyOptions& o) {
      return certify_method(file->scenario(), method, zo, {}, o, file->name());
    });
    py::list names, units;
    for (const auto& s : file->stage(Stage::kPostFault).states()) {
      names.append(s.name);
      units.append(s.unit);
    }
    fields["model"] = file->name();
    fields["states"] = names;
    fields["units"] = units;
    fields["degree"] = zo.degree;
    fields["V"] = py::cast(c.V);  // in y = x − SEP
    return {"certify", fields};
  }
  zo.phi = gfl_phi(phi_given, "certify");
  const Params p = with_rf(params, rf, "certify");
  zo.degree = degree.value_or(zo.degree);
  AtrmOptions ao;
  ao.v0 = v0;
  ao.k0 = k0;
  // An empty list is a bad value here, not the library's "the model's default" (degrees=None).
  if (degrees && degrees->empty()) throw Error("certify: degrees needs at least one degree");
  if (degrees) ao.degrees = *degrees;
  auto [c, fields] = certified(level, search, t_max, [&](const CertifyOptions& o) {
    return certify_method(gfl_scenario(GflModel(p)), method, zo, ao, o);
  });
  fields["rf_ohm"] = p.Rf_ohm;
  fields["V"] = py::cast(c.V);  // the built-in's V(delta, omega)
  return {"certify", fields};
}

}  // namespace

void bind_certify(py::module_& m) {
  m.def("certify", &certify_command, py::kw_only(), none("model"), arg("method") = "zubov",
        none("degree"), none("phi"), none("v0"), none("k0"), none("degrees"), none("level"),
        none("rf"), none("params"), arg("search").noconvert() = true, none("t_max"),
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
