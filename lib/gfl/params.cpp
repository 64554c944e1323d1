#include "lib/gfl/params.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "lib/error.h"
#include "lib/number_text.h"
#include "lib/units.h"

namespace lyapkit {

const std::vector<ParamInfo>& param_table() {
  static const std::vector<ParamInfo> table = {
      {"Xc", &Params::Xc, "p.u.", "converter-side reactance", -100, 100},
      {"Rc", &Params::Rc, "p.u.", "converter-side resistance", 0, 100},
      {"Xg", &Params::Xg, "p.u.", "grid reactance", -100, 100},
      {"Rg", &Params::Rg, "p.u.", "grid resistance", 0, 100},
      {"Rl", &Params::Rl, "p.u.", "load resistance", 0, 100},
      {"Xl", &Params::Xl, "p.u.", "load reactance", -100, 100},
      {"Ug", &Params::Ug, "p.u.", "grid voltage", 0.01, 10},
      {"Ki", &Params::Ki, "1/s^2 per p.u.", "PLL integral gain", 0.1, 1e4},
      {"Kp", &Params::Kp, "1/s per p.u.", "PLL proportional gain", 0.01, 1e3},
      {"Ic", &Params::Ic, "p.u.", "converter current", 1e-3, 10},
      {"phi_I", &Params::phi_I, "rad", "current angle to the PLL d-axis", -kPi, kPi},
      {"Rf_ohm", &Params::Rf_ohm, "ohm", "fault resistance", 1e-3, 1e6},
  };
  return table;
}

const ParamInfo& param_info(const std::string& key, const std::string& where) {
  for (const auto& info : param_table())
    if (key == info.key) return info;
  std::string known;
  for (const auto& info : param_table()) known += std::string(known.empty() ? "" : " ") + info.key;
  throw Error(fmt::format("{}: unknown parameter '{}' (known: {})", where, key, known));
}

void check_param_range(const ParamInfo& info, double value, const std::string& where) {
  if (!(value >= info.min && value <= info.max))
    throw Error(fmt::format("{}: {} must be in [{:g}, {:g}] {} ({}), got {:g}", where, info.key,
                            info.min, info.max, info.unit, info.meaning, value));
}

void Params::set(const std::string& key, const std::string& value) {
  const std::string where = fmt::format("parameter override '{}={}'", key, value);
  const ParamInfo& info = param_info(key, where);
  this->*info.member = parse_decimal(value, where);
}

void Params::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(fmt::format("parameter override: expected KEY=VALUE, got '{}'", assignment));
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

void Params::load_toml(const std::string& path) {
  if (path.empty()) throw Error("parameter file: the file name is empty");
  const std::string where = "parameter file " + path;
  if (!std::filesystem::is_regular_file(path) || !std::ifstream(path).good())
    throw Error(
        fmt::format("{}: cannot open file (missing, unreadable or not a regular file)", where));
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}: line {}: {}", where, e.source().begin.line, e.description()));
  }
  for (const auto& [key, node] : table) {
    const ParamInfo& info = param_info(std::string(key.str()), where);
    const auto value = node.value<double>();
    // Integers written in hex, octal or binary carry a format flag; inf and nan are floats.
    const bool decimal =
        node.is_floating_point() ||
        (node.is_integer() && node.as_integer()->flags() == toml::value_flags::none);
    if (!value || !decimal || !std::isfinite(*value))
      throw Error(fmt::format(
          "{}: line {}: parameter {} must be a decimal number (not a string, boolean, array, "
          "table, hex/octal/binary integer, inf or nan)",
          where, node.source().begin.line, info.key));
    this->*info.member = *value;
  }
}

void Params::validate(const char* where) const {
  for (const auto& info : param_table()) check_param_range(info, this->*info.member, where);
  auto require = [where](bool ok, const char* key, const char* rule, double got) {
    if (!ok) throw Error(fmt::format("{}: {} must be {}, got {}", where, key, rule, got));
  };
  require(std::hypot(Rg, Xg) > 0, "Zg = Rg + jXg", "non-zero", std::hypot(Rg, Xg));
  require(std::hypot(Rl, Xl) > 0, "Zl = Rl + jXl", "non-zero", std::hypot(Rl, Xl));
}

}  // namespace lyapkit
