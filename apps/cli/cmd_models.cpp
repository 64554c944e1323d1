// `lyapkit models`: the models `--model NAME` accepts (the built-in GFL converter and the files
// shipped in models/), with their state counts. models/gfl.toml, the same system as a file, is
// shown as the built-in's file: `--model gfl` is the built-in.
#include <fmt/format.h>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"

namespace lyapkit::cli {

namespace {

constexpr const char* kBuiltinDescription =
    "the paper's GFL converter PLL (built in; SPEC §1, Table VI defaults)";

void run(bool json) {
  std::vector<ShippedModel> models = shipped_models();
  std::optional<std::string> builtin_file;
  for (auto it = models.begin(); it != models.end(); ++it)
    if (it->name == kBuiltinModel) {
      builtin_file = it->path;
      models.erase(it);
      break;
    }
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    list.push_back({{"name", kBuiltinModel},
                    {"states", 2},
                    {"path", builtin_file ? nlohmann::json(*builtin_file) : nullptr},
                    {"description", kBuiltinDescription}});
    for (const ShippedModel& m : models)
      list.push_back({{"name", m.name},
                      {"states", m.states},
                      {"path", m.path},
                      {"description", m.description}});
    print_json({{"models", list}});
    return;
  }
  fmt::print("{:<16} {:>6}  {}\n", "name", "states", "description");
  fmt::print("{:<16} {:>6}  {}{}\n", kBuiltinModel, 2, kBuiltinDescription,
             builtin_file ? " (as a file: " + *builtin_file + ")" : std::string());
  for (const ShippedModel& m : models)
    fmt::print("{:<16} {:>6}  {} ({})\n", m.name, m.states, m.description, m.path);
}

}  // namespace

void register_models(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "models", "List the models --model NAME accepts (built-in and shipped model files)");
  auto json = std::make_shared<bool>(false);
  command->add_flag("--json", *json, "Print one JSON object on stdout instead of a table");
  command->callback([json] { run(*json); });
}

}  // namespace lyapkit::cli
