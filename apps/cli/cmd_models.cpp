// `lyapkit models`: the models `--model NAME` accepts (the built-in GFL converter and the files
// shipped in models/), with their state counts.
#include <fmt/format.h>

#include "apps/cli/common.h"
#include "apps/cli/model_option.h"

namespace lyapkit::cli {

namespace {

constexpr const char* kBuiltinDescription =
    "the paper's GFL converter PLL (built in; SPEC §1, Table VI defaults)";

void run(bool json) {
  const std::vector<ShippedModel> models = shipped_models();
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    list.push_back({{"name", kBuiltinModel},
                    {"states", 2},
                    {"path", nullptr},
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
  fmt::print("{:<16} {:>6}  {}\n", kBuiltinModel, 2, kBuiltinDescription);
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
