#include "lib/params.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "lib/error.h"

namespace lyapkit {

const std::vector<ParamInfo>& param_table() {
  static const std::vector<ParamInfo> table = {
      {"Xc", &Params::Xc, "p.u.", "converter-side reactance"},
      {"Rc", &Params::Rc, "p.u.", "converter-side resistance"},
      {"Xg", &Params::Xg, "p.u.", "grid reactance"},
      {"Rg", &Params::Rg, "p.u.", "grid resistance"},
      {"Rl", &Params::Rl, "p.u.", "load resistance"},
      {"Xl", &Params::Xl, "p.u.", "load reactance"},
      {"Ug", &Params::Ug, "p.u.", "grid voltage"},
      {"Ki", &Params::Ki, "1/s^2 per p.u.", "PLL integral gain"},
      {"Kp", &Params::Kp, "1/s per p.u.", "PLL proportional gain"},
      {"Ic", &Params::Ic, "p.u.", "converter current"},
      {"phi_I", &Params::phi_I, "rad", "current angle to the PLL d-axis"},
      {"Rf_ohm", &Params::Rf_ohm, "ohm", "fault resistance"},
  };
  return table;
}

namespace {

const ParamInfo& find_key(const std::string& key, const std::string& where) {
  for (const auto& info : param_table())
    if (key == info.key) return info;
  std::string known;
  for (const auto& info : param_table()) known += std::string(known.empty() ? "" : " ") + info.key;
  throw Error(fmt::format("{}: unknown parameter '{}' (known: {})", where, key, known));
}

double parse_number(const std::string& key, const std::string& text, const std::string& where) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value))
    throw Error(
        fmt::format("{}: parameter {} must be a finite number, got '{}'", where, key, text));
  return value;
}

}  // namespace

void Params::set(const std::string& key, const std::string& value) {
  const ParamInfo& info = find_key(key, "--set");
  this->*info.member = parse_number(key, value, "--set");
}

void Params::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(fmt::format("--set: expected KEY=VALUE, got '{}'", assignment));
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

void Params::load_toml(const std::string& path) {
  const std::string where = "--config " + path;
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
    const ParamInfo& info = find_key(std::string(key.str()), where);
    const auto value = node.value<double>();
    if (!value || !std::isfinite(*value))
      throw Error(
          fmt::format("{}: line {}: parameter {} must be a finite number (not a string, "
                      "boolean, array or table)",
                      where, node.source().begin.line, info.key));
    this->*info.member = *value;
  }
}

void Params::validate() const {
  auto require = [](bool ok, const char* key, const char* rule, double got) {
    if (!ok) throw Error(fmt::format("model: {} must be {}, got {}", key, rule, got));
  };
  require(Rc >= 0, "Rc", ">= 0", Rc);
  require(Rg >= 0, "Rg", ">= 0", Rg);
  require(Rl >= 0, "Rl", ">= 0", Rl);
  require(std::hypot(Rg, Xg) > 0, "Zg = Rg + jXg", "non-zero", std::hypot(Rg, Xg));
  require(std::hypot(Rl, Xl) > 0, "Zl = Rl + jXl", "non-zero", std::hypot(Rl, Xl));
  require(Ug > 0, "Ug", "> 0", Ug);
  require(Ki > 0, "Ki", "> 0", Ki);
  require(Kp > 0, "Kp", "> 0", Kp);
  require(Ic > 0, "Ic", "> 0", Ic);
  require(Rf_ohm > 0, "Rf_ohm", "> 0 (a bolted fault leaves no synchronising voltage)", Rf_ohm);
}

}  // namespace lyapkit
