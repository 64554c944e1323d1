// lyapkit.codegen (`lyapkit codegen --method zubov`): the evaluator header (SPEC §7) of Zubov's
// V of the built-in GFL or of a model file (model=), as text. The GIL is released while
// computing.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "apps/python/arguments.h"
#include "apps/python/result.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/emit/evaluator_codegen.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "solvers/option_words.h"

namespace lyapkit::python {

namespace {

// The generator options of codegen's lang ("c", "cpp"), precision ("double", "float") and
// scheme ("horner", "horner2"); throws Error naming the field that is neither.
CodegenOptions codegen_options(const std::string& lang, const std::string& precision,
                               const std::string& scheme) {
  CodegenOptions options;
  options.language = codegen_language(lang, "codegen", "lang");
  options.precision = codegen_precision(precision, "codegen", "precision");
  options.scheme = evaluation_scheme(scheme, "codegen", "scheme");
  return options;
}

// The header of `spec` named `name`, its region proved unless `uncertified`, as text (also
// written to `out` when given). `Model`: GflModel or ModelFile.
template <class Model>
std::string header(const Model& model, EvaluatorSpec spec, const std::string& name,
                   const CodegenOptions& options, const std::optional<std::string>& out,
                   bool uncertified) {
  spec.name = name;
  if (!uncertified) {
    py::gil_scoped_release release;
    certify_evaluator(model, spec);
  }
  if (out) write_evaluator(*out, spec, options);
  return generate_evaluator(spec, options);
}

// `codegen --method zubov --model FILE`: the header for the model's states.
std::string codegen_model_command(const ModelFile& model, const std::optional<int>& degree,
                                  const std::optional<std::vector<double>>& phi,
                                  const CodegenOptions& options, const std::string& name,
                                  const std::string& arithmetic,
                                  const std::optional<std::string>& out, bool uncertified) {
  if (!uncertified && model.dimension() > kMaxCertifyStates)
    throw Error(fmt::format(
        "codegen: model {} has {} states; the interval proof covers n <= {}, so there is no "
        "certified header (uncertified writes the sampled one, not proved)",
        model.name(), model.dimension(), kMaxCertifyStates));
  const int m = degree.value_or(uncertified ? ZubovOptions{}.degree
                                            : default_certify_degree(model.dimension()));
  const ZubovLyapunovOptions o = model_zubov_options(m, phi, "v", arithmetic, "codegen");
  std::optional<EvaluatorSpec> spec;
  {
    py::gil_scoped_release release;
    spec.emplace(
        zubov_evaluator_spec(model, build_zubov_lyapunov(model.scenario(), o, "codegen"), o));
  }
  return header(model, *spec, name, options, out, uncertified);
}

// `codegen --method zubov`: the evaluator header (SPEC §7) as text, also written to `out`
// when given; the same banner inputs as the CLI's.
std::string codegen_command(const ModelFile* file, const std::optional<int>& degree_given,
                            const std::optional<std::vector<double>>& phi_given,
                            const std::optional<double>& rf, const OptionalParams& params,
                            const std::string& lang, const std::string& precision,
                            const std::string& name, const std::optional<std::string>& scheme_given,
                            const std::optional<bool>& wrap_given, const std::string& arithmetic,
                            const std::optional<int>& rays_given,
                            const std::optional<std::string>& out, bool uncertified) {
  if (file) {
    refuse_gfl_options("codegen", *file,
                       {{"rf", rf.has_value()},
                        {"params", params.has_value()},
                        {"scheme", scheme_given.has_value()},
                        {"wrap", wrap_given.has_value()},
                        {"rays", rays_given.has_value()}});
    const CodegenOptions options = codegen_options(lang, precision, "horner2");
    validate_evaluator_name(name);
    return codegen_model_command(*file, degree_given, phi_given, options, name, arithmetic, out,
                                 uncertified);
  }
  const Params p = with_rf(params, rf, "codegen");
  const CodegenOptions options = codegen_options(lang, precision, scheme_given.value_or("horner2"));
  validate_evaluator_name(name);
  const ZubovLyapunovOptions o =
      zubov_options(degree_given.value_or(ZubovLyapunovOptions{}.degree), phi_given, "v",
                    arithmetic, rays_given.value_or(CriticalLevelOptions{}.rays), "codegen");
  const GflModel model(p);
  std::optional<ZubovLyapunov> build;
  {
    py::gil_scoped_release release;
    build.emplace(build_zubov_lyapunov(gfl_scenario(model), o, "codegen"));
  }
  EvaluatorSpec spec = zubov_evaluator_spec(model, *build, o);
  if (!wrap_given.value_or(true)) spec.states[0].period.reset();
  return header(model, spec, name, options, out, uncertified);
}

}  // namespace

void bind_codegen(py::module_& m) {
  m.def("codegen", &codegen_command, py::kw_only(), none("model"), none("degree"), none("phi"),
        none("rf"), none("params"), arg("lang") = "c", arg("precision") = "double",
        arg("name") = "lyapkit_v", none("scheme"), arg("wrap").noconvert() = py::none(),
        arg("arithmetic") = "exact", none("rays"), none("out"),
        arg("uncertified").noconvert() = false,
        "Evaluator header of Zubov's V (`lyapkit codegen --method zubov`) as text, its "
        "is_inside the certified region (uncertified=True: only the sampled is_inside_sampled, "
        "not proved); written to "
        "`out` too when given. scheme horner2 (or horner), wrap True, rays 720 by default. With "
        "model=ModelFile (`codegen --model FILE`): the header for that model's states.");
}

}  // namespace lyapkit::python
