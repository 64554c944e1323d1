// `--model NAME|FILE.toml` (SPEC §8): which model a command runs on. No --model, or
// `--model gfl`, is the built-in GFL converter (lib/gfl/model.h, the paper's system, unchanged);
// another NAME is a model file shipped in models/ (installed in BIN/../share/lyapkit/models,
// else the source tree's); anything containing '/' or ending in ".toml" is a model file path.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "symbolic/model/model_file.h"

namespace lyapkit::cli {

inline constexpr const char* kBuiltinModel = "gfl";

// Adds --model to a subcommand.
void add_model_option(CLI::App& command, std::optional<std::string>& target);

// True when `model` selects the built-in GFL converter (empty, or "gfl").
bool is_builtin_gfl(const std::optional<std::string>& model);

// The file a NAME or path stands for; throws Error "--model: unknown model 'X' (models: ...)"
// for a NAME that is not shipped, or naming the path when the file does not exist.
std::string model_path(const std::string& name_or_file);

// model_path, then ModelFile::load with the command's --set overrides (KEY=VALUE on the model's
// parameters). --config is refused with a model file (its keys are the GFL's).
ModelFile load_model_file(const std::string& name_or_file, const std::vector<std::string>& sets);

// Throws Error unless the command runs on the built-in GFL converter: `COMMAND: --model NAME:
// METHOD applies only to the built-in GFL converter (--model gfl)`.
void require_builtin_gfl(const std::optional<std::string>& model, const char* command,
                         const char* method);

// With a model file, --config (GFL keys) does not apply: throws Error naming it when given.
void refuse_config_with_model(const std::optional<std::string>& config);

struct ShippedModel {
  std::string name, path, description;
  int states = 0;
};
// The model files in the models directory, by name; the built-in "gfl" is listed by the
// `models` command itself.
std::vector<ShippedModel> shipped_models();

}  // namespace lyapkit::cli
