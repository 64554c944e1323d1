// `lyapkit codegen --method zubov|atrm [method options] --lang c|cpp --precision double|float
// --name NAME --out FILE [--no-wrap]` (SPEC §7): writes the self-contained evaluator header of
// solvers/emit/evaluator_codegen.h for the method's V and level: Zubov's V^(M) with its critical
// level c (--degree, --phi, --double, --rays), or ATRM's best sampled expansion (proved here) V^(N)
// with k0 (--v0, --k0, --degrees, --margin; solvers/methods/atrm.h). The other method's options are
// refused. With `--model NAME|FILE.toml` (SPEC §8): Zubov's V^(M) of the model file's post-fault
// SEP (solvers/methods/zubov_lyapunov.h); n ≠ 2 states give the array functions NAME_value(x)
// etc. NAME_is_inside is the certified region (solvers/certify/certified_evaluator.h: the interval
// proof), for the built-in model and model files of up to 3 states (M: default_certify_degree);
// when no level certifies the command fails, unless `--uncertified` asks for the sampled header
// (NAME_is_inside_sampled, SPEC §7). `--certificate CERT.json` reuses the proof of `certify
// --out` (solvers/certify/certificate_file.h) after checking it was made for this V and model.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "apps/cli/shared_options.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/certify/certificate_file.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/emit/evaluator_codegen.h"
#include "solvers/methods/atrm.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "solvers/option_words.h"

namespace lyapkit::cli {

namespace {

struct CodegenCommand : ModelCommand {
  std::string method;
  int degree = 16;
  std::vector<double> phi = {1.0, 0.0, 0.05};
  std::optional<double> rf_ohm;
  bool use_double = false;
  int rays = 720;
  std::string lang = "c", precision = "double", name = "lyapkit_v", out, scheme = "horner2";
  bool no_wrap = false;
  bool uncertified = false;
  std::string certificate;  // --certificate: a stored proof to reuse
  // --method atrm
  std::vector<double> v0;
  std::optional<double> k0;
  std::optional<double> margin;
  std::vector<int> degrees;
  std::vector<std::string> given;  // the method options given on the command line
  bool phi_given = false;
};

// The options that only the built-in GFL converter takes.
const std::vector<std::string> kGflOnlyOptions = {"--rf", "--rays", "--config", "--no-wrap",
                                                  "--scheme"};

const std::vector<std::string> kZubovOptions = {"--degree", "--phi", "--double", "--rays"};
const std::vector<std::string> kAtrmOptions = {"--v0", "--k0", "--degrees", "--margin"};

// Refuses the options of the method not chosen.
void refuse_other_method_options(const CodegenCommand& cmd) {
  const auto& other = cmd.method == "zubov" ? kAtrmOptions : kZubovOptions;
  for (const auto& name : cmd.given)
    if (std::find(other.begin(), other.end(), name) != other.end())
      throw Error(fmt::format("codegen: {} is an option of --method {}, not of --method {}", name,
                              cmd.method == "zubov" ? "atrm" : "zubov", cmd.method));
}

EvaluatorSpec zubov_spec(const GflModel& model, const CodegenCommand& cmd) {
  ZubovLyapunovOptions bo;
  bo.degree = cmd.degree;
  bo.phi = gfl_phi(cmd.phi, "codegen");
  bo.arithmetic = cmd.use_double ? Arithmetic::kDouble : Arithmetic::kExact;
  bo.level = CriticalLevelOptions::box_rays(cmd.rays);
  return zubov_evaluator_spec(model, build_zubov_lyapunov(gfl_scenario(model), bo, "codegen"), bo);
}

// "certified c = C (NAME_is_inside)" or, without a certificate, the sampled level and its name.
std::string region_text(double level, const nlohmann::json& c_certified, const std::string& name) {
  if (c_certified.is_null())
    return fmt::format("sampled c = {:.6f}, {}_is_inside_sampled: NOT PROVED", level, name);
  return fmt::format("certified c = {:.6f} ({}_is_inside)", c_certified.get<double>(), name);
}

// The ATRM options of the command line (validated by the library).
AtrmOptions atrm_options(const CodegenCommand& cmd) {
  AtrmOptions o;
  if (!cmd.v0.empty()) o.v0 = cmd.v0;
  o.k0 = cmd.k0;
  o.margin = cmd.margin;
  if (!cmd.degrees.empty()) o.degrees = cmd.degrees;
  o.estimate_cct = false;
  o.certify = false;  // the header's region is proved once, by certify_evaluator
  o.validate("atrm");
  return o;
}

// The best sampled expansion's V and its level k0 (proved by the caller); refused when no
// expansion passes the sampled check.
EvaluatorSpec atrm_spec(const GflModel& model, const CodegenCommand& cmd) {
  const AtrmOptions o = atrm_options(cmd);
  const AtrmResult r = atrm(gfl_scenario(model), o);
  const AtrmExpansion& used = r.reported();
  if (!r.sampled)
    throw Error(fmt::format(
        "codegen: no ATRM expansion passes its sampled check on {{V <= k0 = {:.6g}}} (last, N = "
        "{}: {}); no evaluator written",
        used.level, used.degree, used.reason));
  EvaluatorSpec spec = gfl_evaluator_spec(used.V, used.level, model.sep_delta());
  spec.method = "atrm";
  std::string v0;
  for (const auto& t : r.V0.terms())  // graded order: by degree, then descending x1 power
    v0 += fmt::format("{}{} x1^{} x2^{}", v0.empty() ? "" : " + ", t.value, t.alpha[0], t.alpha[1]);
  std::vector<int> degrees;
  std::vector<double> t_s;
  for (const auto& x : r.expansions) {
    degrees.push_back(x.degree);
    t_s.push_back(x.t_s);
  }
  spec.inputs = {
      {"V0", v0 + (r.sound_start ? " (sound start: A^T P + P A = -I)" : " (--v0)")},
      {"k0", fmt::format("{}", r.k0)},
      {"degrees", fmt::format("{}", fmt::join(degrees, ", "))},
      {"t_s", fmt::format("{} s (one per expansion)", fmt::join(t_s, ", "))},
      {"used",
       fmt::format("N = {}, the best sampled expansion, at t = {} s", used.degree, used.t_used)},
      {"sampled check", "passed (level check of V on rays, c >= k0)"},
      {"rf", fmt::format("{} ohm", model.params().Rf_ohm)},
  };
  add_parameters(spec, model.params());
  return spec;
}

// `--model`: Zubov's V^(M) of a model file, the header for its states.
EvaluatorSpec model_spec(const ModelFile& model, const CodegenCommand& cmd) {
  ZubovLyapunovOptions o;
  o.degree = !cmd.uncertified && !was_given(cmd.given, "--degree")
                 ? default_certify_degree(model.dimension())
                 : cmd.degree;
  if (cmd.phi_given) o.phi = cmd.phi;
  o.arithmetic = cmd.use_double ? Arithmetic::kDouble : Arithmetic::kExact;
  return zubov_evaluator_spec(model, build_zubov_lyapunov(model.scenario(), o, "codegen"), o);
}

// The checks of the command line before any work, in the order the user meets them (the
// method, --lang, --precision, --scheme, the other method's options, --name, --out,
// --certificate against --uncertified, --json with the header on stdout); returns the
// generator's options.
CodegenOptions checked_options(const CodegenCommand& cmd, bool builtin) {
  if (cmd.method != "zubov" && cmd.method != "atrm")
    throw Error(fmt::format("codegen: --method must be zubov or atrm, got '{}'", cmd.method));
  if (!builtin && cmd.method != "zubov")
    throw Error(
        fmt::format("codegen: --model {} takes --method zubov (ATRM is the built-in "
                    "GFL model's)",
                    *cmd.model));
  CodegenOptions options;
  options.language = codegen_language(cmd.lang, "codegen", "--lang");
  options.precision = codegen_precision(cmd.precision, "codegen", "--precision");
  options.scheme = evaluation_scheme(cmd.scheme, "codegen", "--scheme");
  refuse_other_method_options(cmd);
  validate_evaluator_name(cmd.name);
  if (cmd.out.empty()) throw Error("codegen: --out FILE is required");
  if (cmd.uncertified && !cmd.certificate.empty())
    throw Error("codegen: --certificate and --uncertified exclude each other");
  refuse_json_on_stdout("codegen", cmd.common.json, cmd.out, "header");
  return options;
}

// The header's certified level: the stored proof's (--certificate) or a new proof's; null with
// --uncertified. `Model`: GflModel or ModelFile.
template <class Model>
nlohmann::json certified_level(const Model& model, EvaluatorSpec& spec, const CodegenCommand& cmd,
                               const std::optional<StoredCertificate>& stored) {
  if (stored) return *add_stored_region(model, spec, *stored, cmd.certificate).c_certified;
  if (!cmd.uncertified) return *certify_evaluator(model, spec).c_certified;
  return nullptr;
}

// The header to write: its spec with the certified region, the certified level (null with
// --uncertified), the model's --json fields and the end of the "wrote" line.
struct Header {
  EvaluatorSpec spec;
  nlohmann::json c_certified, fields;
  std::string about;
};

// `--model`: the header of Zubov's V^(M) of a model file (n <= 3 states unless --uncertified).
Header model_header(const CodegenCommand& cmd, const std::optional<StoredCertificate>& stored) {
  const ModelFile model = load_model_file(*cmd.model, cmd.common.sets);
  if (!cmd.uncertified && model.dimension() > kMaxCertifyStates)  // before V is built
    throw Error(fmt::format(
        "codegen: model {} has {} states; the interval proof covers n <= {}, so there is no "
        "certified header (--uncertified writes the sampled one, not proved)",
        model.name(), model.dimension(), kMaxCertifyStates));
  Header h{model_spec(model, cmd), {}, {}, {}};
  h.spec.name = cmd.name;
  h.c_certified = certified_level(model, h.spec, cmd, stored);
  const Eigen::VectorXd& sep = h.spec.equilibrium;
  h.fields = {{"model", model.name()},
              {"states", model.dimension()},
              {"equilibrium", std::vector<double>(sep.data(), sep.data() + sep.size())}};
  h.about = fmt::format("zubov V^({}) of model {} ({} states), {}", h.spec.V.degree(), model.name(),
                        model.dimension(), region_text(h.spec.level, h.c_certified, cmd.name));
  return h;
}

// The built-in GFL's header of Zubov's V^(M) or ATRM's best sampled expansion.
Header builtin_header(const CodegenCommand& cmd, const Params& params,
                      const std::optional<StoredCertificate>& stored) {
  const GflModel model(params);
  Header h{cmd.method == "zubov" ? zubov_spec(model, cmd) : atrm_spec(model, cmd), {}, {}, {}};
  h.spec.name = cmd.name;
  if (cmd.no_wrap) h.spec.states[0].period.reset();
  const bool wrap = h.spec.states[0].period.has_value();
  const double sep_delta = h.spec.equilibrium[0];
  h.c_certified = certified_level(model, h.spec, cmd, stored);
  h.fields = {{"wrap", wrap}, {"sep_delta", sep_delta}};
  h.about = fmt::format("{} V^({}), {}, delta_s = {:.6f} rad{}", cmd.method, h.spec.V.degree(),
                        region_text(h.spec.level, h.c_certified, cmd.name), sep_delta,
                        wrap ? "" : ", no wrap");
  return h;
}

// Writes the header to --out, or prints it when --out is stdout (not through a temporary file:
// that would replace the /dev/stdout link), then prints its --json object (both models' fields
// and the model's) or, unless the header went to stdout, "wrote OUT (LANG PRECISION, ABOUT)".
void print(const CodegenCommand& cmd, const CodegenOptions& options, const Header& h,
           const Stopwatch& clock) {
  const bool to_stdout = names_stdout(cmd.out);
  if (to_stdout)
    fmt::print("{}", generate_evaluator(h.spec, options));
  else
    write_evaluator(cmd.out, h.spec, options);
  if (cmd.common.json) {
    nlohmann::json j = {{"out", cmd.out},
                        {"name", cmd.name},
                        {"method", cmd.method},
                        {"lang", cmd.lang},
                        {"precision", cmd.precision},
                        {"degree", h.spec.V.degree()},
                        {"critical_level", h.spec.level},
                        {"certified_level", h.c_certified},
                        {"decision", cmd.uncertified ? "sampled" : "certified"},
                        {"seconds", clock.seconds()}};
    j.update(h.fields);
    return print_json(j);
  }
  if (!to_stdout)
    fmt::print("wrote {} ({} {}, {})\n", cmd.out, cmd.lang == "c" ? "C99" : "C++17", cmd.precision,
               h.about);
}

// Parse (the checks in the order the user meets them, the stored proof read and checked before
// V is built) → call → print.
void run(const CodegenCommand& cmd) {
  const bool builtin = is_builtin_gfl(cmd.model);
  if (!builtin) refuse_gfl_only_options("codegen", cmd.given, kGflOnlyOptions, *cmd.model);
  const Params params = builtin ? load_params(cmd.common, cmd.rf_ohm, "codegen") : Params{};
  const CodegenOptions options = checked_options(cmd, builtin);
  const std::optional<StoredCertificate> stored =
      cmd.certificate.empty()
          ? std::nullopt
          : std::optional(read_certificate(cmd.certificate, "codegen --certificate"));
  const Stopwatch clock;
  print(cmd, options, builtin ? builtin_header(cmd, params, stored) : model_header(cmd, stored),
        clock);
}

}  // namespace

void register_codegen(CLI::App& app) {
  auto cmd = std::make_shared<CodegenCommand>();
  CLI::App* command = add_model_command(
      app, "codegen",
      "Self-contained C99/C++17 evaluator header of V, its gradient and its certified region",
      *cmd);
  command->add_option("--method", cmd->method, "zubov or atrm")->required();
  add_integer_option(*command, "--degree", cmd->degree,
                     "Zubov truncation degree M (2..40; default 16; with --model the certify "
                     "default: 16 for 2 states, 6 for 3)");
  add_method_options(*command, cmd->phi, cmd->v0, cmd->k0);
  add_integer_list_option(*command, "--degrees", cmd->degrees,
                          "ATRM expansion degrees N1,N2,.. (default 6,10,14,18,22; the best "
                          "certified expansion is used)");
  add_number_option(*command, "--margin", cmd->margin,
                    "ATRM sound start: k0 = margin x level of V0 (default 0.9)");
  add_number_option(*command, "--rf", cmd->rf_ohm, "Fault resistance, ohm (default: Rf_ohm)");
  command->add_flag("--double", cmd->use_double, "Double-precision Zubov construction");
  add_integer_option(*command, "--rays", cmd->rays, "Rays of the critical-level search");
  command->add_option("--lang", cmd->lang, "c (C99) or cpp (C++17)")->capture_default_str();
  command->add_option("--precision", cmd->precision, "double or float")->capture_default_str();
  command->add_option("--name", cmd->name, "Prefix of the generated names (a C identifier)")
      ->capture_default_str();
  command->add_option("--out", cmd->out, "Header file to write")->required();
  command
      ->add_option("--scheme", cmd->scheme,
                   "horner (nested Horner) or horner2 (second-order Horner, faster)")
      ->capture_default_str();
  command->add_flag("--no-wrap", cmd->no_wrap, "Do not wrap delta - delta_s to (-pi, pi]");
  command->add_flag("--uncertified", cmd->uncertified,
                    "Skip the interval proof: only the sampled test NAME_is_inside_sampled, not "
                    "proved (the default header's NAME_is_inside is the certified region)");
  command->add_option("--certificate", cmd->certificate,
                      "Reuse the proof of certify --out (checked to match this V and model) "
                      "instead of proving again");
  command->callback([cmd, command] {
    for (const auto* names : {&kZubovOptions, &kAtrmOptions, &kGflOnlyOptions})
      for (const auto& name : *names)
        if (command->count(name) > 0) cmd->given.push_back(name);
    cmd->phi_given = command->count("--phi") > 0;
    run(*cmd);
  });
}

}  // namespace lyapkit::cli
