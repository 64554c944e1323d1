// `lyapkit atrm [--v0 a,b,c --k0 K] [--degrees N1,N2,..] [--rf OHM] [--t-max S]`: ATRM (SPEC §4) —
// the trajectory-reversing expansions, t_s of each with what stopped it, each region's level check
// on rays (sampled), the best sampled expansion's estimated CCT against the real one, and the
// interval prover's decision on its region {V ≤ k0} (`certified`, solvers/certify/certify.h). With
// `--model NAME|FILE.toml` (SPEC §8) the same for a model file's post-fault SEP, n states
// (solvers/methods/atrm_n.h), with the coverage of the simulated reference domain.
#include <fmt/format.h>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "apps/cli/shared_options.h"
#include "solvers/methods/atrm_report.h"

namespace lyapkit::cli {

namespace {

struct AtrmCommand {
  CommonOptions common;
  std::optional<std::string> model;
  std::vector<double> v0;
  std::optional<double> k0;
  std::vector<int> degrees;
  std::optional<double> rf_ohm;
  std::optional<double> margin;
  std::vector<std::string> given;  // the options given on the command line
  std::optional<double> t_max;     // s, of the eCCT and the real CCT
};

// The options that only the built-in GFL converter takes.
const std::vector<std::string> kGflOnlyOptions = {"--rf", "--config"};

// `--model`: ATRM expansions for a model file's post-fault SEP, the reported expansion's level
// check, eCCT against the real CCT (with a [fault] stage) and coverage of the reference domain.
void run_model(const AtrmCommand& cmd) {
  Stopwatch clock;
  refuse_gfl_only_options("atrm", cmd.given, kGflOnlyOptions, *cmd.model);
  const ModelFile model = load_model_file(*cmd.model, cmd.common.sets);
  AtrmNOptions o;
  o.v0 = cmd.v0;
  o.k0 = cmd.k0;
  o.margin = cmd.margin;
  if (!cmd.degrees.empty()) o.degrees = cmd.degrees;
  o.ecct = ecct_options(cmd.t_max, "atrm");
  ZubovAssessmentNOptions ao;
  ao.ecct = o.ecct;
  const AtrmNResult r = atrm_n(model, o);
  const AtrmAssessmentN a = assess_atrm(model, r, ao);
  const double seconds = clock.seconds();
  if (cmd.common.json)
    print_json(nlohmann::json::parse(to_json(r, o, a, model, seconds)));
  else
    fmt::print("{}", report(r, a, model, seconds));
}

void run(const AtrmCommand& cmd) {
  if (!is_builtin_gfl(cmd.model)) return run_model(cmd);
  Stopwatch clock;
  Params params = load_params(cmd.common, cmd.rf_ohm, "atrm");
  AtrmOptions o;
  if (const auto v0 = gfl_v0(cmd.v0, "atrm")) o.v0 = *v0;
  o.k0 = cmd.k0;
  o.margin = cmd.margin;
  if (!cmd.degrees.empty()) o.degrees = cmd.degrees;
  o.ecct = ecct_options(cmd.t_max, "atrm");
  o.validate("atrm");
  const GflModel model(params);
  const AtrmResult r = atrm(model, o);
  const double seconds = clock.seconds();
  if (cmd.common.json)
    print_json(nlohmann::json::parse(to_json(r, o, model, seconds)));
  else
    fmt::print("{}", report(r, model, seconds));
}

}  // namespace

void register_atrm(CLI::App& app) {
  auto* command = app.add_subcommand(
      "atrm", "ATRM trajectory-reversing Lyapunov function, t_s and estimated CCT");
  auto cmd = std::make_shared<AtrmCommand>();
  add_model_option(*command, cmd->model);
  add_common_options(*command, cmd->common);
  add_number_list_option(*command, "--v0", cmd->v0,
                         "Start V0 = a x1^2 + b x1 x2 + c x2^2, as a,b,c (n states: the x_i x_j, "
                         "i <= j, in graded order)");
  add_number_option(*command, "--k0", cmd->k0, "Level of the start region {V0 <= k0}");
  add_integer_list_option(*command, "--degrees", cmd->degrees,
                          "Expansion degrees N1,N2,.. (default 6,10,14,18,22)");
  add_number_option(*command, "--rf", cmd->rf_ohm, "Fault resistance, ohm (default: Rf_ohm)");
  add_number_option(*command, "--margin", cmd->margin,
                    "Sound start: k0 = margin x critical level of V0 (default 0.9)");
  add_t_max_option(*command, cmd->t_max);
  command->callback([cmd, command] {
    cmd->given = given_options(*command);
    run(*cmd);
  });
}

}  // namespace lyapkit::cli
