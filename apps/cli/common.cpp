#include "apps/cli/common.h"

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "lib/error.h"

namespace lyapkit::cli {

void add_common_options(CLI::App& command, CommonOptions& options) {
  command.add_option("--config", options.config,
                     "TOML file of system parameters (keys as in --set)");
  command.add_option("--set", options.sets,
                     "Override one parameter, KEY=VALUE (keys: Xc Rc Xg Rg Rl Xl Ug Ki Kp Ic phi_I "
                     "Rf_ohm; p.u., rad, ohm); repeatable");
  command.add_flag("--json", options.json, "Print one JSON object on stdout instead of tables");
}

Params load_params(const CommonOptions& options) {
  Params params;
  if (!options.config.empty()) params.load_toml(options.config);
  for (const auto& s : options.sets) params.apply_override(s);
  return params;
}

Params load_params(const CommonOptions& options, const std::optional<double>& rf_ohm,
                   const char* command) {
  Params params = load_params(options);
  if (rf_ohm) {
    if (!(*rf_ohm > 0) || !std::isfinite(*rf_ohm))
      throw Error(
          fmt::format("{}: --rf must be a finite number > 0 ohm, got {}", command, *rf_ohm));
    params.Rf_ohm = *rf_ohm;
  }
  return params;
}

std::vector<Polynomial2::Term> parse_phi_terms(const std::string& text) {
  std::vector<Polynomial2::Term> terms;
  std::istringstream list(text);
  for (std::string item; std::getline(list, item, ';');) {
    std::istringstream in(item);
    Polynomial2::Term t{};
    char c1 = 0, c2 = 0;
    in >> t.i >> c1 >> t.j >> c2 >> t.value;
    if (in.fail() || !(in >> std::ws).eof() || c1 != ',' || c2 != ',' || t.i < 0 || t.j < 0 ||
        !std::isfinite(t.value))
      throw Error(
          fmt::format("--phi-terms: expected i,j,c;i,j,c;... with integer powers, got '{}'", item));
    terms.push_back(t);
  }
  return terms;
}

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string optional_text(const std::optional<double>& v, const char* spec) {
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string("none");
}

// Invalid UTF-8 (e.g. in a file name the user gave) is replaced, never an exception.
void print_json(const nlohmann::json& object) {
  std::cout << object.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

}  // namespace lyapkit::cli
