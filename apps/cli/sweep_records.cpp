#include "apps/cli/sweep_records.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "lib/error.h"

namespace lyapkit::cli {

namespace {

bool is_record(const nlohmann::json& j) {
  return j.is_object() && j.contains("point") && j["point"].is_object() && j.contains("index") &&
         j["index"].is_number_unsigned() && j.contains("status") && j["status"].is_string();
}

// Whether `text` is how a record `lyapkit sweep` writes begins (`{"point":`), or a part of that.
bool begins_as_record(const std::string& text) {
  const std::string start = "{\"point\":";
  const std::size_t n = std::min(text.size(), start.size());
  return text.compare(0, n, start, 0, n) == 0;
}

}  // namespace

SweepFile read_sweep_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: {}: cannot open the file", what, path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  SweepFile file;
  file.bytes = text.size();
  std::size_t begin = 0;
  for (int line = 1; begin < text.size(); ++line) {
    const std::size_t end = text.find('\n', begin);
    const std::string body =
        text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
    if (!is_record(j)) {
      if (end == std::string::npos && j.is_discarded() && begins_as_record(body)) {
        file.truncated = true;
        break;
      }
      throw Error(fmt::format("{}: {} line {}: not a sweep record (SPEC §9)", what, path, line));
    }
    file.records.push_back(std::move(j));
    file.lines.push_back(body);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return file;
}

std::string point_key(const nlohmann::json& point) { return point.dump(); }

}  // namespace lyapkit::cli
