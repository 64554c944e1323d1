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

struct CertifyCommand {
  CommonOptions common;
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
  std::optional<std::string> model;
  std::vector<std::string> given;  // the options given on the command line
  std::string out;                 // --out: the certificate file
  std::optional<double> t_max;     // s, of the eCCT and the real CCT
};

// The options that only the built-in GFL converter takes.
const std::vector<std::string> kGflOnlyOptions = {"--rf", "--config", "--v0", "--k0", "--degrees"};

void require_certified(const CertifyCommand& cmd, CertifyDecision decision, double level) {
  if (cmd.require_certified && decision != CertifyDecision::kCertified) {
    std::cerr << fmt::format(
        "lyapkit: certify: not certified at c = {:.6g}: {} (--require-certified)\n", level,
        decision_name(decision));
    throw ExitCode{3};
  }
}

// `--model`: V^(M) of a model file and its certificate with the model's true dynamics.
void run_model(const CertifyCommand& cmd) {
  refuse_gfl_only_options("certify", cmd.given, kGflOnlyOptions, *cmd.model);
  CertifyOptions o;
  o.level = cmd.level;
  o.search = !cmd.no_search;
  o.ecct = ecct_options(cmd.t_max, "certify");
  const ModelFile model = load_model_file(*cmd.model, cmd.common.sets);
  ZubovLyapunovOptions zo;
  zo.degree =
      was_given(cmd.given, "--degree") ? cmd.degree : default_certify_degree(model.dimension());
  if (was_given(cmd.given, "--phi")) zo.phi = cmd.phi;
  const CertifiedCandidate c = certify_method(model, cmd.method, zo, o);
  const CertifyResult& r = c.result;
  if (cmd.common.json) {
    nlohmann::json j = {{"method", c.method},
                        {"candidate", c.note},
                        {"model", model.name()},
                        {"degree", zo.degree}};
    add_state_fields(j, model.stage(Stage::kPostFault).states());
    j.update(nlohmann::json::parse(to_json(r)));
    print_json(j);
  } else {
    fmt::print("certify {}: {}\n", c.method, c.note);
    fmt::print("{}", report(r, model.scenario()));
  }
  require_certified(cmd, r.decision, r.level);
  if (!cmd.out.empty())
    write_certificate(cmd.out,
                      fmt::format("{} V^({}) of model {}", c.method, zo.degree, model.name()), r,
                      fingerprint(c.V), fingerprint(model), "certify --out");
}

void run(const CertifyCommand& cmd) {
  refuse_json_on_stdout("certify", cmd.common.json, cmd.out, "proof");
  if (!is_builtin_gfl(cmd.model)) return run_model(cmd);
  Params params = load_params(cmd.common, cmd.rf_ohm, "certify");
  CertifyOptions o;
  o.level = cmd.level;
  o.search = !cmd.no_search;
  o.ecct = ecct_options(cmd.t_max, "certify");
  ZubovLyapunovOptions zo;
  zo.degree = cmd.degree;
  zo.phi = gfl_phi(cmd.phi, "certify");
  AtrmOptions ao;
  if (!cmd.v0.empty()) ao.v0 = cmd.v0;
  ao.k0 = cmd.k0;
  if (!cmd.degrees.empty()) ao.degrees = cmd.degrees;
  const GflModel model(params);
  const CertifiedCandidate c = certify_method(model, cmd.method, zo, ao, o);
  const CertifyResult& r = c.result;
  if (cmd.common.json) {
    nlohmann::json j = {{"method", c.method}, {"candidate", c.note}, {"rf_ohm", params.Rf_ohm}};
    j.update(nlohmann::json::parse(to_json(r)));
    print_json(j);
  } else {
    fmt::print("certify {}: {}, R_f = {:g} ohm\n", c.method, c.note, params.Rf_ohm);
    fmt::print("{}", report(r, gfl_scenario(model)));
  }
  require_certified(cmd, r.decision, r.level);
  if (!cmd.out.empty())
    write_certificate(cmd.out, fmt::format("{} V^({}) of the built-in gfl", c.method, c.V.degree()),
                      r, gfl_fingerprint(c.V), fingerprint(model), "certify --out");
}

}  // namespace

void register_certify(CLI::App& app) {
  auto* command = app.add_subcommand(
      "certify",
      "Interval (Arb) proof that {x in B : V <= c} settles on the SEP: certified, refuted (with a "
      "counterexample) or not decided; the largest certified level");
  auto cmd = std::make_shared<CertifyCommand>();
  add_common_options(*command, cmd->common);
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
  add_model_option(*command, cmd->model);
  command->callback([cmd, command] {
    cmd->given = given_options(*command);
    run(*cmd);
  });
}

}  // namespace lyapkit::cli
