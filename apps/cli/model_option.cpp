#include "apps/cli/model_option.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "lib/error.h"
#include "lib/model_spec.h"

#ifndef LYAPKIT_MODELS_DIR
#error "LYAPKIT_MODELS_DIR (the source tree's models/) must be defined by the build"
#endif

namespace lyapkit::cli {

namespace fs = std::filesystem;

namespace {

// The installed models directory (BIN/../share/lyapkit/models) if it exists, else the source
// tree's.
fs::path models_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        (exe.parent_path() / ".." / "share" / "lyapkit" / "models").lexically_normal();
    if (fs::is_directory(installed, ec)) return installed;
  }
  return fs::path(LYAPKIT_MODELS_DIR);
}

bool is_path(const std::string& text) {
  return text.find('/') != std::string::npos ||
         (text.size() > 5 && text.compare(text.size() - 5, 5, ".toml") == 0);
}

}  // namespace

void add_model_option(CLI::App& command, std::optional<std::string>& target) {
  command.add_option("--model", target,
                     "Model: a built-in NAME (see `lyapkit models`; default gfl, the paper's "
                     "converter) or a model FILE.toml");
}

bool is_builtin_gfl(const std::optional<std::string>& model) {
  return !model || *model == kBuiltinModel;
}

std::string model_path(const std::string& name_or_file) {
  if (name_or_file.empty()) throw Error("--model: empty model name");
  std::error_code ec;
  if (is_path(name_or_file)) {
    if (!fs::is_regular_file(name_or_file, ec))
      throw Error(fmt::format("--model: {}: no such model file", name_or_file));
    return name_or_file;
  }
  const fs::path file = models_dir() / (name_or_file + ".toml");
  if (fs::is_regular_file(file, ec)) return file.string();
  std::string names = kBuiltinModel;
  for (const ShippedModel& m : shipped_models())
    if (m.name != kBuiltinModel) names += ", " + m.name;  // gfl is the built-in
  throw Error(
      fmt::format("--model: unknown model '{}' (models: {}; or a FILE.toml)", name_or_file, names));
}

ModelFile load_model_file(const std::string& name_or_file, const std::vector<std::string>& sets) {
  return ModelFile::load(model_path(name_or_file), sets);
}

void require_builtin_gfl(const std::optional<std::string>& model, const char* command,
                         const char* method) {
  if (!is_builtin_gfl(model))
    throw Error(
        fmt::format("{}: --model {}: {} applies only to the built-in GFL converter "
                    "(--model {})",
                    command, *model, method, kBuiltinModel));
}

void refuse_config_with_model(const std::optional<std::string>& config) {
  if (config)
    throw Error(
        fmt::format("--config {}: its keys are the built-in GFL converter's; set a model "
                    "file's parameters with --set KEY=VALUE",
                    *config));
}

std::vector<ShippedModel> shipped_models() {
  std::vector<ShippedModel> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(models_dir(), ec)) {
    if (entry.path().extension() != ".toml") continue;
    const ModelSpec spec = read_model_spec(entry.path().string());
    out.push_back({entry.path().stem().string(), entry.path().string(), spec.description,
                   static_cast<int>(spec.states.size())});
  }
  std::sort(out.begin(), out.end(),
            [](const ShippedModel& a, const ShippedModel& b) { return a.name < b.name; });
  return out;
}

}  // namespace lyapkit::cli
