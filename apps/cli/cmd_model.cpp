// `lyapkit model`: the three stages, equilibria, switching jump and SCR (SPEC §1); with
// `--model NAME|FILE.toml`, a model file's stages, equilibria and eigenvalues (SPEC §8).
#include "apps/cli/common.h"
#include "apps/cli/model_option.h"
#include "solvers/model_report.h"

namespace lyapkit::cli {

namespace {

void run(const ModelCommand& cmd) {
  if (is_builtin_gfl(cmd.model))
    return print_result(GflModel(load_params(cmd.common)), cmd.common.json);
  refuse_config_with_model(cmd.common.config);
  print_result(load_model_file(*cmd.model, cmd.common.sets), cmd.common.json);
}

}  // namespace

void register_model(CLI::App& app) {
  auto cmd = std::make_shared<ModelCommand>();
  CLI::App* command =
      add_model_command(app, "model", "Stages, equilibria, switching jump and SCR", *cmd);
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli
