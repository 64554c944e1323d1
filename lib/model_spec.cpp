#include "lib/model_spec.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lib/error.h"

namespace lyapkit {
namespace {

enum class Kind { kNumber, kText };

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

bool has_control_character(const std::string& text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return std::iscntrl(static_cast<unsigned char>(c)) != 0; });
}

// A one-line text (name, description, a unit): it is printed in reports, messages and the
// banners of generated headers.
std::string one_line_text(const ModelSpec& spec, const toml::node& node, const std::string& key) {
  if (!node.is_string()) spec.fail(line_of(node), key, "must be a string");
  std::string text = *node.value<std::string>();
  if (has_control_character(text))
    spec.fail(line_of(node), key, "must be one line of text (no control characters)");
  return text;
}

void read_section(const ModelSpec& spec, const toml::node& node, const std::string& name, Kind kind,
                  ModelSpec::Section& section) {
  const toml::table* table = node.as_table();
  if (!table) spec.fail(line_of(node), name, "must be a table");
  section.present = true;
  section.line = line_of(node);
  for (const auto& [key, value] : *table) {
    ModelSpec::Entry entry{std::string(key.str()), line_of(value), 0.0, {}};
    const std::string where = name + "." + entry.key;
    if (kind == Kind::kNumber) {
      const auto number = value.value<double>();
      if (!value.is_number() || !number || !is_model_number(*number))
        spec.fail(entry.line, where, std::string("must be ") + kModelNumberRule);
      entry.number = *number;
    } else {
      const auto text = value.value<std::string>();
      if (!value.is_string()) spec.fail(entry.line, where, "must be a string (an expression)");
      entry.text = *text;
    }
    section.entries.push_back(std::move(entry));
  }
  // toml++ tables are ordered by key; the file's order matters for [derived].
  std::stable_sort(section.entries.begin(), section.entries.end(),
                   [](const auto& a, const auto& b) { return a.line < b.line; });
}

std::vector<std::string> read_strings(const ModelSpec& spec, const toml::node& node,
                                      const std::string& name) {
  const toml::array* array = node.as_array();
  if (!array) spec.fail(line_of(node), name, "must be an array of strings");
  std::vector<std::string> out;
  for (const auto& item : *array) {
    if (!item.is_string()) spec.fail(line_of(item), name, "must be an array of strings");
    out.push_back(one_line_text(spec, item, name));
  }
  return out;
}

ModelSpec from_table(const toml::table& table, const std::string& source) {
  ModelSpec spec;
  spec.source = source;
  for (const auto& [key_view, node] : table) {
    const std::string key(key_view.str());
    if (key == "name") {
      spec.name = one_line_text(spec, node, key);
    } else if (key == "description") {
      spec.description = one_line_text(spec, node, key);
    } else if (key == "states") {
      spec.states = read_strings(spec, node, key);
      spec.states_line = line_of(node);
    } else if (key == "units") {
      spec.units = read_strings(spec, node, key);
    } else if (key == "periodic") {
      read_section(spec, node, key, Kind::kNumber, spec.periodic);
    } else if (key == "parameters") {
      read_section(spec, node, key, Kind::kNumber, spec.parameters);
    } else if (key == "derived") {
      read_section(spec, node, key, Kind::kText, spec.derived);
    } else if (key == "dynamics") {
      read_section(spec, node, key, Kind::kText, spec.dynamics);
    } else if (key == "equilibrium") {
      read_section(spec, node, key, Kind::kNumber, spec.equilibrium);
    } else if (key == "fault") {
      read_section(spec, node, key, Kind::kNumber, spec.fault);
    } else if (key == "post_fault") {
      read_section(spec, node, key, Kind::kNumber, spec.post_fault);
    } else if (key == "jump") {
      read_section(spec, node, key, Kind::kText, spec.jump);
    } else {
      spec.fail(line_of(node), key,
                "unknown key (expected name, description, states, units, periodic, parameters, "
                "derived, dynamics, equilibrium, fault, post_fault, jump)");
    }
  }
  if (spec.states.empty()) spec.fail(1, "states", "missing: list the state names");
  if (!spec.dynamics.present) spec.fail(1, "dynamics", "missing: one expression per state");
  return spec;
}

}  // namespace

bool is_model_number(double x) {
  return std::isfinite(x) && (x == 0.0 || std::fpclassify(x) == FP_NORMAL);
}

std::string message_text(const std::string& text, size_t max_chars) {
  std::string out;
  for (char c : text) {
    if (out.size() >= max_chars) return out + "...";
    if (std::iscntrl(static_cast<unsigned char>(c)))
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    else
      out += c;
  }
  return out;
}

void ModelSpec::fail(int line, const std::string& key, const std::string& message) const {
  throw Error(fmt::format("{}:{}: {}: {}", source, line, message_text(key), message));
}

ModelSpec parse_model_spec(const std::string& text, const std::string& source) {
  try {
    return from_table(toml::parse(text, source), source);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                            message_text(std::string(e.description()), 200)));
  }
}

ModelSpec read_model_spec(const std::string& path) {
  std::ifstream in(path);
  std::error_code ec;
  const bool regular = std::filesystem::is_regular_file(path, ec);
  const auto bytes = regular ? std::filesystem::file_size(path, ec) : 0;
  if (!regular || ec || !in.good())
    throw Error(
        fmt::format("{}: cannot open model file (missing, unreadable or not a regular "
                    "file)",
                    path));
  if (bytes > static_cast<std::uintmax_t>(kMaxModelFileBytes))
    throw Error(fmt::format("{}: {} bytes; a model file holds at most {}", path, bytes,
                            kMaxModelFileBytes));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_model_spec(text.str(), path);
}

}  // namespace lyapkit
