#include "apps/explorer/model_folder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <system_error>

#include "apps/explorer/api.h"

namespace lyapkit::explorer {

namespace fs = std::filesystem;

namespace {

bool is_model_name(const std::string& text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

// Whether `file` (canonical) lies inside `folder` (canonical), component by component.
bool inside(const fs::path& file, const fs::path& folder) {
  const auto [f, _] = std::mismatch(folder.begin(), folder.end(), file.begin(), file.end());
  return f == folder.end();
}

}  // namespace

RequestedModel resolve_model(const std::string& command, const std::string& value,
                             const fs::path& folder) {
  if (is_model_name(value)) return {value, ""};
  const auto refuse = [&](const std::string& why) {
    return ApiError{400, fmt::format("{}: model: '{}' {}", command, value, why)};
  };
  if (folder.empty())
    throw refuse(
        "is not a model name (see /api/models); this server offers no model files (serve "
        "--models DIR offers the FILE.toml in DIR)");
  if (std::any_of(value.begin(), value.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw refuse("holds a control character");
  const fs::path relative(value);
  if (relative.is_absolute())
    throw refuse("is an absolute path; give a FILE.toml relative to the models folder");
  if (std::any_of(relative.begin(), relative.end(), [](const fs::path& p) { return p == ".."; }))
    throw refuse("leaves the models folder ('..')");
  if (relative.extension() != ".toml") throw refuse("is not a FILE.toml");
  std::error_code ec;
  const fs::path file = fs::canonical(folder / relative, ec);  // every link resolved
  if (ec) throw refuse("is not a file in the models folder");
  if (!inside(file, folder)) throw refuse("leads outside the models folder (a link)");
  const auto status = fs::status(file, ec);
  if (ec || !fs::is_regular_file(status)) throw refuse("is not a file in the models folder");
  const auto modified = fs::last_write_time(file, ec);
  return {file.string(), ec ? std::string() : std::to_string(modified.time_since_epoch().count())};
}

}  // namespace lyapkit::explorer
