// `lyapkit certify --method zubov|atrm [--degree M] [--phi q0,q1,q2] [--v0 a,b,c --k0 K]
// [--degrees N1,..] [--level C] [--t-max S] [--require-certified] [--out CERT.json]`: an interval
// proof (Arb) that the region {x ∈ B : V ≤ c} settles on the SEP (solvers/certify/certify.h) —
// certified, refuted with a ball-checked counterexample, or not decided (where and why) — the
// largest certified level and its eCCT. `--out` stores the proof for `codegen --certificate`
// (solvers/certify/certificate_file.h).
// With `--model NAME|FILE.toml` (SPEC §8) the same for a model file's post-fault SEP, n ≤ 3
// states, Zubov only (solvers/certify/certify.h).
#include <fmt/format.h>

#include <iostream>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "apps/cli/shared_options.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/certify/certificate_file.h"
#include "solvers/certify/certify_report.h"
#include "solvers/methods/certify_method.h"
#include "solvers/state_fields.h"

namespace lyapkit::cli {

namespace {

struct CertifyCommand : ModelCommand {
  std::string method = "zubov";
  int degree = 16;
  std::vector<double> phi = {1.0, 0.0, 0.05};
  std::vector<double> v0;
  std::optional<double> k0;
  std::vector<int> degrees;
  std::optional<double> level;
  std::optional<double> rf_ohm;
  bool no_search = false;
  bool require_certified = false;
  std::vector<std::string> given;  // the options given on the command line
  std::string out;                 // --out: the certificate file
  std::optional<double> t_max;     // s, of the eCCT and the real CCT
};

// The options that only the built-in GFL converter takes.
const std::vector<std::string> kGflOnlyOptions = {"--rf", "--config", "--v0", "--k0", "--degrees"};

CertifyOptions certify_options(const CertifyCommand& cmd) {
  CertifyOptions o;
  o.level = cmd.level;
  o.search = !cmd.no_search;
  o.ecct = ecct_options(cmd.t_max, "certify");
  return o;
}

// Prints c's certificate on `scenario` (--json: `fields` and its to_json; the text: "certify
// METHOD: NOTE" and `heading`, then its report), exits 3 with --require-certified when it is not
// certified, and writes it to --out as `subject` with V's and the dynamics' fingerprints.
void finish(const CertifyCommand& cmd, const CertifiedCandidate& c, nlohmann::json fields,
            const std::string& heading, const FaultScenario& scenario, const std::string& subject,
            const std::string& v_fingerprint, const std::string& dynamics_fingerprint) {
  const CertifyResult& r = c.result;
  if (cmd.common.json) {
    fields.update({{"method", c.method}, {"candidate", c.note}});
    fields.update(nlohmann::json::parse(to_json(r)));
    print_json(fields);
  } else {
    fmt::print("certify {}: {}{}\n", c.method, c.note, heading);
    fmt::print("{}", report(r, scenario));
  }
  if (cmd.require_certified && r.decision != CertifyDecision::kCertified) {
    std::cerr << fmt::format(
        "lyapkit: certify: not certified at c = {:.6g}: {} (--require-certified)\n", r.level,
        decision_name(r.decision));
    throw ExitCode{3};
  }
  if (!cmd.out.empty())
    write_certificate(cmd.out, subject, r, v_fingerprint, dynamics_fingerprint, "certify --out");
}

// `--model`: V^(M) of a model file and its certificate with the model's true dynamics.
void run_model(const CertifyCommand& cmd) {
  refuse_gfl_only_options("certify", cmd.given, kGflOnlyOptions, *cmd.model);
  const ModelFile model = load_model_file(*cmd.model, cmd.common.sets);
  ZubovLyapunovOptions zo;
  zo.degree =
      was_given(cmd.given, "--degree") ? cmd.degree : default_certify_degree(model.dimension());
  if (was_given(cmd.given, "--phi")) zo.phi = cmd.phi;
  const CertifiedCandidate c =
      certify_method(model.scenario(), cmd.method, zo, {}, certify_options(cmd), model.name());
  nlohmann::json j = {{"model", model.name()}, {"degree", zo.degree}};
  add_state_fields(j, model.stage(Stage::kPostFault).states());
  finish(cmd, c, j, "", model.scenario(),
         fmt::format("{} V^({}) of model {}", c.method, zo.degree, model.name()), fingerprint(c.V),
         fingerprint(model));
}

void run(const CertifyCommand& cmd) {
  refuse_json_on_stdout("certify", cmd.common.json, cmd.out, "proof");
  if (!is_builtin_gfl(cmd.model)) return run_model(cmd);
  Params params = load_params(cmd.common, cmd.rf_ohm, "certify");
  ZubovLyapunovOptions zo;
  zo.degree = cmd.degree;
  zo.phi = gfl_phi(cmd.phi, "certify");
  AtrmOptions ao;
  if (!cmd.v0.empty()) ao.v0 = cmd.v0;
  ao.k0 = cmd.k0;
  if (!cmd.degrees.empty()) ao.degrees = cmd.degrees;
  const GflModel model(params);
  const CertifiedCandidate c =
      certify_method(gfl_scenario(model), cmd.method, zo, ao, certify_options(cmd));
  finish(cmd, c, {{"rf_ohm", params.Rf_ohm}}, fmt::format(", R_f = {:g} ohm", params.Rf_ohm),
         gfl_scenario(model), fmt::format("{} V^({}) of the built-in gfl", c.method, c.V.degree()),
         gfl_fingerprint(c.V), fingerprint(model));
}

}  // namespace

void register_certify(CLI::App& app) {
  auto cmd = std::make_shared<CertifyCommand>();
  CLI::App* command = add_model_command(
      app, "certify",
      "Interval (Arb) proof that {x in B : V <= c} settles on the SEP: certified, refuted (with a "
      "counterexample) or not decided; the largest certified level",
      *cmd);
  command->add_option("--method", cmd->method, "zubov or atrm")->capture_default_str();
  add_integer_option(*command, "--degree", cmd->degree,
                     "Zubov truncation degree M (2..40; --model with 3 states: default 6)");
  add_method_options(*command, cmd->phi, cmd->v0, cmd->k0);
  add_integer_list_option(*command, "--degrees", cmd->degrees,
                          "ATRM expansion degrees N1,N2,.. (default 6,10,14,18,22)");
  add_number_option(*command, "--level", cmd->level,
                    "Level c to prove (default: 0.99 x the sampled critical level)");
  add_number_option(*command, "--rf", cmd->rf_ohm, "Fault resistance, ohm (default: Rf_ohm)");
  command->add_flag("--no-search", cmd->no_search,
                    "Prove the level only; no search for the largest certified level");
  command->add_flag("--require-certified", cmd->require_certified,
                    "Exit 3 when the level is not certified");
  add_t_max_option(*command, cmd->t_max);
  command->add_option("--out", cmd->out,
                      "Write the proof to this file (JSON) for codegen --certificate");
  command->callback([cmd, command] {
    cmd->given = given_options(*command);
    run(*cmd);
  });
}

}  // namespace lyapkit::cli
