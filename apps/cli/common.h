// What every lyapkit command shares: --config, --set, --json, the model they describe, and
// output helpers (JSON on stdout alone with --json, human tables otherwise).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "lib/poly/polynomial.h"
#include "lib/stopwatch.h"

namespace lyapkit::cli {

struct CommonOptions {
  std::optional<std::string> config;  // given, even empty, means read it
  std::vector<std::string> sets;
  bool json = false;
};

// Adds --config, --set and --json to a subcommand.
void add_common_options(CLI::App& command, CommonOptions& options);

// What a command on a model reads besides its own options: the common ones and --model.
struct ModelCommand {
  CommonOptions common;
  std::optional<std::string> model;  // empty or "gfl": the built-in GFL converter
};

// Adds the subcommand NAME to `app` with --model (apps/cli/model_option.h) and, in the second
// form, the common options; the command adds its own options and callback.
CLI::App* add_model_command(CLI::App& app, const std::string& name, const std::string& help,
                            std::optional<std::string>& model);
CLI::App* add_model_command(CLI::App& app, const std::string& name, const std::string& help,
                            ModelCommand& cmd);

// Numeric options read with the one grammar of lib/number_text.h (CLI11's own conversion
// takes hex and spaces and drops empty list items), so `--rf ''`, `--rf 1,,2` or `0x10` fail
// naming the option. Each takes exactly one argument per use; a list option may be repeated
// and splits its arguments at commas. Range checks stay with the library.
CLI::Option* add_number_option(CLI::App& command, const std::string& name, double& target,
                               const std::string& help);
CLI::Option* add_number_option(CLI::App& command, const std::string& name,
                               std::optional<double>& target, const std::string& help);
CLI::Option* add_integer_option(CLI::App& command, const std::string& name, int& target,
                                const std::string& help);
CLI::Option* add_number_list_option(CLI::App& command, const std::string& name,
                                    std::vector<double>& target, const std::string& help);
CLI::Option* add_integer_list_option(CLI::App& command, const std::string& name,
                                     std::vector<int>& target, const std::string& help);
// Table VI defaults, then --config, then each --set in order.
Params load_params(const CommonOptions& options);
// load_params with a command's optional --rf OHM applied; throws Error ("COMMAND: --rf:
// Rf_ohm must be in [...] ohm ...") for a value outside the library's range.
Params load_params(const CommonOptions& options, const std::optional<double>& rf_ohm,
                   const char* command);

// Parses --phi-terms "i,j,c;i,j,c;..." (further φ terms c·x1^i x2^j); throws Error naming the
// option for anything else.
std::vector<Polynomial::Term> parse_phi_terms(const std::string& text);

// Prints one JSON object on stdout: a library result's to_json() fields, whose numbers the
// library checked (solvers/report_json_internal.h: one that is not finite is an Error naming
// its field, never a silent null), beside at most the command's own options and timing.
void print_json(const nlohmann::json& object);
// print_json of a library result's to_json() text (one JSON object).
void print_json_text(const std::string& json);

// Prints a library result (parse → call → print): with --json its to_json() through
// print_json_text, else its report() text; print_report for a result whose to_json() and
// report() are members.
template <class Result>
void print_result(const Result& result, bool json) {
  if (json) return print_json_text(to_json(result));
  std::cout << report(result) << std::flush;
}
template <class Result>
void print_report(const Result& result, bool json) {
  if (json) return print_json_text(result.to_json());
  std::cout << result.report() << std::flush;
}

// While one lives, print_json hands each object to `sink` instead of printing it: `lyapkit
// sweep` runs a command per point through the command's own code and keeps its --json object.
class JsonCapture {
 public:
  explicit JsonCapture(std::function<void(const nlohmann::json&)> sink);
  ~JsonCapture();
  JsonCapture(const JsonCapture&) = delete;
  JsonCapture& operator=(const JsonCapture&) = delete;

 private:
  std::function<void(const nlohmann::json&)> previous_;
};

// Parses `args` (the command's name first, then its options) into a fresh program holding only
// the command `add` registers; with `run`, the command's callback runs (its --json object goes
// to print_json). Without `run` every option is read and checked but the command does not run.
// Throws what the parse or the command throws (CLI::ParseError, Error, ...).
void parse_command(void (*add)(CLI::App&), std::vector<std::string> args, bool run);

// Thrown by a command after its output to make lyapkit exit with `code` (e.g. 3: `certify
// --require-certified` on an uncertified result); main prints nothing more.
struct ExitCode {
  int code;
};

// The commands; each adds its subcommand with its callback.
void register_model(CLI::App& app);
void register_models(CLI::App& app);
void register_sd(CLI::App& app);
void register_cct(CLI::App& app);
void register_zubov(CLI::App& app);
void register_ablm(CLI::App& app);
void register_atrm(CLI::App& app);
void register_codegen(CLI::App& app);
void register_certify(CLI::App& app);
void register_simulate(CLI::App& app);
void register_network(CLI::App& app);
void register_sweep(CLI::App& app);
void register_sweep_merge(CLI::App& app);
void register_sweep_report(CLI::App& app);
void register_serve(CLI::App& app);

}  // namespace lyapkit::cli
