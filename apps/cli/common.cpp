#include "apps/cli/common.h"

#include <iostream>

namespace lyapkit::cli {

void add_common_options(CLI::App& command, CommonOptions& options) {
  command.add_option("--config", options.config,
                     "TOML file of system parameters (keys as in --set)");
  command.add_option("--set", options.sets,
                     "Override one parameter, KEY=VALUE (keys: Xc Rc Xg Rg Rl Xl Ug Ki Kp Ic phi_I "
                     "Rf_ohm; p.u., rad, ohm); repeatable");
  command.add_flag("--json", options.json, "Print one JSON object on stdout instead of tables");
}

Params load_params(const CommonOptions& options) {
  Params params;
  if (!options.config.empty()) params.load_toml(options.config);
  for (const auto& s : options.sets) params.apply_override(s);
  return params;
}

void print_json(const nlohmann::json& object) { std::cout << object.dump(2) << "\n"; }

}  // namespace lyapkit::cli
