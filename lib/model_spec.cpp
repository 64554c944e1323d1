#include "lib/model_spec.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lib/error.h"

namespace lyapkit {
namespace {

enum class Kind { kNumber, kText };

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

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
      if (!value.is_number() || !number || !std::isfinite(*number))
        spec.fail(entry.line, where, "must be a finite number");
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
    out.push_back(*item.value<std::string>());
  }
  return out;
}

ModelSpec from_table(const toml::table& table, const std::string& source) {
  ModelSpec spec;
  spec.source = source;
  for (const auto& [key_view, node] : table) {
    const std::string key(key_view.str());
    const auto text = [&] {
      if (!node.is_string()) spec.fail(line_of(node), key, "must be a string");
      return *node.value<std::string>();
    };
    if (key == "name") {
      spec.name = text();
    } else if (key == "description") {
      spec.description = text();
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

void ModelSpec::fail(int line, const std::string& key, const std::string& message) const {
  throw Error(fmt::format("{}:{}: {}: {}", source, line, key, message));
}

ModelSpec parse_model_spec(const std::string& text, const std::string& source) {
  try {
    return from_table(toml::parse(text, source), source);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                            e.description()));
  }
}

ModelSpec read_model_spec(const std::string& path) {
  std::ifstream in(path);
  if (!std::filesystem::is_regular_file(path) || !in.good())
    throw Error(
        fmt::format("{}: cannot open model file (missing, unreadable or not a regular "
                    "file)",
                    path));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_model_spec(text.str(), path);
}

}  // namespace lyapkit
