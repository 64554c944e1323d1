// `lyapkit atrm [--v0 a,b,c --k0 K] [--degrees N1,N2,..] [--rf OHM] [--t-max S]`: ATRM (SPEC §4) —
// the trajectory-reversing expansions, t_s of each with what stopped it, each region's level check
// on rays (sampled), the best sampled expansion's estimated CCT against the real one, and the
// interval prover's decision on its region {V ≤ k0} (`certified`, solvers/certify/). With
// `--model NAME|FILE.toml` (SPEC §8) the same for a model file's post-fault SEP, n states, with the
// coverage of the simulated reference domain (solvers/methods/atrm.h).
#include <fmt/format.h>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "apps/cli/shared_options.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/methods/atrm_report.h"

namespace lyapkit::cli {

namespace {

struct AtrmCommand : ModelCommand {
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

void run(const AtrmCommand& cmd) {
  Stopwatch clock;
  AtrmOptions o;
  if (!cmd.v0.empty()) o.v0 = cmd.v0;
  o.k0 = cmd.k0;
  o.margin = cmd.margin;
  o.degrees = cmd.degrees;
  o.ecct = ecct_options(cmd.t_max, "atrm");
  std::optional<ModelFile> file;
  std::optional<FaultScenario> builtin;
  if (is_builtin_gfl(cmd.model)) {
    builtin.emplace(gfl_scenario(GflModel(load_params(cmd.common, cmd.rf_ohm, "atrm"))));
  } else {
    refuse_gfl_only_options("atrm", cmd.given, kGflOnlyOptions, *cmd.model);
    file.emplace(load_model_file(*cmd.model, cmd.common.sets));
  }
  const FaultScenario& scenario = file ? file->scenario() : *builtin;
  // Braced: the run, then its time.
  const AtrmReport report{scenario, file ? file->name() : kBuiltinModel, atrm(scenario, o),
                          clock.seconds()};
  print_report(report, cmd.common.json);
}

}  // namespace

void register_atrm(CLI::App& app) {
  auto cmd = std::make_shared<AtrmCommand>();
  CLI::App* command = add_model_command(
      app, "atrm", "ATRM trajectory-reversing Lyapunov function, t_s and estimated CCT", *cmd);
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
