// What every lyapkit command shares: --config, --set, --json, the model they describe, and
// output helpers (JSON on stdout alone with --json, human tables otherwise).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lib/model.h"
#include "lib/polynomial.h"
#include "lib/stopwatch.h"

namespace lyapkit::cli {

struct CommonOptions {
  std::string config;
  std::vector<std::string> sets;
  bool json = false;
};

// Adds --config, --set and --json to a subcommand.
void add_common_options(CLI::App& command, CommonOptions& options);
// Table VI defaults, then --config, then each --set in order.
Params load_params(const CommonOptions& options);
// load_params with a command's optional --rf OHM applied; throws Error ("COMMAND: --rf must
// be > 0 ohm") for a non-positive value.
Params load_params(const CommonOptions& options, const std::optional<double>& rf_ohm,
                   const char* command);

// Parses --phi-terms "i,j,c;i,j,c;..." (further φ terms c·x1^i x2^j); throws Error naming the
// option for anything else.
std::vector<Polynomial2::Term> parse_phi_terms(const std::string& text);

// A number or JSON null.
nlohmann::json optional_json(const std::optional<double>& v);
// fmt `spec` applied to v, or "none".
std::string optional_text(const std::optional<double>& v, const char* spec);

// Prints one JSON object on stdout.
void print_json(const nlohmann::json& object);

// The commands; each adds its subcommand with its callback.
void register_model(CLI::App& app);
void register_sd(CLI::App& app);
void register_cct(CLI::App& app);
void register_zubov(CLI::App& app);
void register_ablm(CLI::App& app);
void register_atrm(CLI::App& app);
void register_codegen(CLI::App& app);
void register_simulate(CLI::App& app);
void register_network(CLI::App& app);

}  // namespace lyapkit::cli
