// `lyapkit cct --rf OHM[,OHM...]`: real critical clearing time by simulation (SPEC §3); with
// `--model NAME|FILE.toml`, of that model's fault scenario (solvers/flow/cct.h, the report
// solvers/flow/cct_report.h).
#include <fmt/format.h>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/flow/cct.h"
#include "solvers/flow/cct_report.h"

namespace lyapkit::cli {

namespace {

// Each --rf value is one real_cct (a fraction of a second); this keeps a run within minutes.
constexpr std::size_t kMaxCctRuns = 100;

struct CctCommand : ModelCommand {
  std::vector<double> rf_ohm;
  bool no_jump = false;
  CctOptions options;
};

// What the command computes: the report's cases (results to fill) and a scenario for each.
struct CctRun {
  CctReport report;
  std::vector<FaultScenario> scenarios;
  std::optional<ModelFile> file;  // keeps a model file's stages alive
};

// The model file's scenario; --rf and --config apply only to the built-in.
CctRun model_file_run(const CctCommand& cmd, CctRun run) {
  if (!cmd.rf_ohm.empty())
    throw Error(
        fmt::format("cct: --rf applies only to the built-in GFL converter; set model {}'s "
                    "own parameters with --set KEY=VALUE",
                    *cmd.model));
  refuse_config_with_model(cmd.common.config);
  const ModelFile& file = run.file.emplace(load_model_file(*cmd.model, cmd.common.sets));
  run.report.model =
      CctModelFile{file.name(), file.source(), file.dimension(), file.scenario().has_jump()};
  run.report.cases.emplace_back();
  run.scenarios.push_back(file.scenario());
  return run;
}

// The built-in at each --rf (default: the parameters' Rf_ohm), all validated first.
CctRun builtin_run(const CctCommand& cmd, const CctOptions& options, CctRun run) {
  const Params base = load_params(cmd.common);
  const std::vector<double> rfs =
      cmd.rf_ohm.empty() ? std::vector<double>{base.Rf_ohm} : cmd.rf_ohm;
  if (rfs.size() > kMaxCctRuns)
    throw Error(fmt::format("cct: at most {} fault resistances (--rf) per run, got {}", kMaxCctRuns,
                            rfs.size()));
  options.validate("cct");
  for (double rf : rfs) {
    Params p = base;
    check_param_range(param_info("Rf_ohm", "cct"), rf, "cct: --rf");
    p.Rf_ohm = rf;
    run.scenarios.push_back(gfl_scenario(GflModel(p)));
    run.report.cases.push_back(gfl_cct_case(p, options));
  }
  return run;
}

void run(const CctCommand& cmd) {
  CctOptions options = cmd.options;
  options.switching_jumps = !cmd.no_jump;
  CctRun start;
  start.report.switching_jumps = options.switching_jumps;
  start.report.tolerance = options.tolerance;
  CctRun r = is_builtin_gfl(cmd.model) ? builtin_run(cmd, options, std::move(start))
                                       : model_file_run(cmd, std::move(start));
  for (std::size_t i = 0; i < r.scenarios.size(); ++i)
    r.report.cases[i].result = real_cct(r.scenarios[i], options);
  print_report(r.report, cmd.common.json);
}

}  // namespace

void register_cct(CLI::App& app) {
  auto cmd = std::make_shared<CctCommand>();
  CLI::App* command =
      add_model_command(app, "cct", "Real critical clearing time by simulation", *cmd);
  add_number_list_option(*command, "--rf", cmd->rf_ohm,
                         "Fault resistance(s), ohm, comma-separated (default: Rf_ohm)");
  command->add_flag("--no-jump", cmd->no_jump, "Omit the switching jumps (shows their effect)");
  add_number_option(*command, "--tolerance", cmd->options.tolerance, "Bisection tolerance, s");
  add_number_option(*command, "--t-max", cmd->options.t_max, "Longest clearing time searched, s");
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli
