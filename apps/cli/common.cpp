#include "apps/cli/common.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>
#include <utility>

#include "apps/cli/model_option.h"
#include "lib/error.h"
#include "lib/number_text.h"

namespace lyapkit::cli {

void add_common_options(CLI::App& command, CommonOptions& options) {
  command.add_option("--config", options.config,
                     "TOML file of system parameters (keys as in --set)");
  command.add_option("--set", options.sets,
                     "Override one parameter, KEY=VALUE (keys: Xc Rc Xg Rg Rl Xl Ug Ki Kp Ic phi_I "
                     "Rf_ohm; p.u., rad, ohm); repeatable");
  command.add_flag("--json", options.json, "Print one JSON object on stdout instead of tables");
}

CLI::App* add_model_command(CLI::App& app, const std::string& name, const std::string& help,
                            std::optional<std::string>& model) {
  CLI::App* command = app.add_subcommand(name, help);
  add_model_option(*command, model);
  return command;
}

CLI::App* add_model_command(CLI::App& app, const std::string& name, const std::string& help,
                            ModelCommand& cmd) {
  CLI::App* command = add_model_command(app, name, help, cmd.model);
  add_common_options(*command, cmd.common);
  return command;
}

namespace {

// An option of one argument read by `parse` (a number_text.h reader) into `target`.
template <class T, class Parse>
CLI::Option* add_parsed_option(CLI::App& command, const std::string& name, T& target,
                               const std::string& help, const char* type_name, Parse parse) {
  return command
      .add_option_function<std::string>(
          name, [&target, name, parse](const std::string& text) { target = parse(text, name); },
          help)
      ->type_name(type_name);
}

}  // namespace

CLI::Option* add_number_option(CLI::App& command, const std::string& name, double& target,
                               const std::string& help) {
  return add_parsed_option(command, name, target, help, "NUMBER", parse_decimal)
      ->default_str(fmt::format("{}", target));
}

CLI::Option* add_number_option(CLI::App& command, const std::string& name,
                               std::optional<double>& target, const std::string& help) {
  return add_parsed_option(command, name, target, help, "NUMBER", parse_decimal);
}

CLI::Option* add_integer_option(CLI::App& command, const std::string& name, int& target,
                                const std::string& help) {
  return add_parsed_option(command, name, target, help, "INTEGER", parse_integer)
      ->default_str(std::to_string(target));
}

namespace {

// A list option of T: each argument split at commas, each item read by `parse_item`.
template <class T, class Parse>
CLI::Option* add_list_option(CLI::App& command, const std::string& name, std::vector<T>& target,
                             const std::string& help, const char* type_name, Parse parse_item) {
  return command
      .add_option_function<std::vector<std::string>>(
          name,
          [&target, name, parse_item](const std::vector<std::string>& texts) {
            target.clear();
            for (const std::string& text : texts)
              for (const std::string& item : split_items(text, name, ','))
                target.push_back(parse_item(item, name));
          },
          help)
      ->type_name(type_name)
      ->default_str(fmt::format("{}", fmt::join(target, ",")))
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace

CLI::Option* add_number_list_option(CLI::App& command, const std::string& name,
                                    std::vector<double>& target, const std::string& help) {
  return add_list_option(command, name, target, help, "NUMBER,...", parse_decimal);
}

CLI::Option* add_integer_list_option(CLI::App& command, const std::string& name,
                                     std::vector<int>& target, const std::string& help) {
  return add_list_option(command, name, target, help, "INTEGER,...", parse_integer);
}

Params load_params(const CommonOptions& options) {
  Params params;
  // The library names the parameter; the flag is added here.
  try {
    if (options.config) params.load_toml(*options.config);
  } catch (const Error& e) {
    throw Error(fmt::format("--config: {}", e.what()));
  }
  for (const auto& s : options.sets) {
    try {
      params.apply_override(s);
    } catch (const Error& e) {
      throw Error(fmt::format("--set: {}", e.what()));
    }
  }
  return params;
}

Params load_params(const CommonOptions& options, const std::optional<double>& rf_ohm,
                   const char* command) {
  Params params = load_params(options);
  if (rf_ohm) {
    check_param_range(param_info("Rf_ohm", command), *rf_ohm, fmt::format("{}: --rf", command));
    params.Rf_ohm = *rf_ohm;
  }
  return params;
}

std::vector<Polynomial::Term> parse_phi_terms(const std::string& text) {
  std::vector<Polynomial::Term> terms;
  if (text.empty()) return terms;
  for (const std::string& item : split_items(text, "--phi-terms", ';')) {
    const auto parts = split_items(item, "--phi-terms", ',');
    if (parts.size() != 3)
      throw Error(
          fmt::format("--phi-terms: expected i,j,c;i,j,c;... with integer powers, got '{}'", item));
    terms.push_back(
        {{parse_integer(parts[0], "--phi-terms i"), parse_integer(parts[1], "--phi-terms j")},
         parse_decimal(parts[2], "--phi-terms c")});
  }
  return terms;
}

namespace {

// print_json's destination while a JsonCapture lives; empty means stdout.
std::function<void(const nlohmann::json&)>& json_sink() {
  static std::function<void(const nlohmann::json&)> sink;
  return sink;
}

}  // namespace

JsonCapture::JsonCapture(std::function<void(const nlohmann::json&)> sink)
    : previous_(std::exchange(json_sink(), std::move(sink))) {}

JsonCapture::~JsonCapture() { json_sink() = std::move(previous_); }

namespace {

// Thrown by the parse-complete callback of a check-only parse: every option has been read and
// checked, and the command's own callback (which owns the state its options write to) is kept
// alive but never reached.
struct ParsedOnly {};

}  // namespace

void parse_command(void (*add)(CLI::App&), std::vector<std::string> args, bool run) {
  CLI::App app;
  add(app);
  if (!run) app.get_subcommand(args.front())->parse_complete_callback([] { throw ParsedOnly{}; });
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  try {
    app.parse(args);
  } catch (const ParsedOnly&) {
  }
}

// Invalid UTF-8 (e.g. in a file name the user gave) is replaced, never an exception.
void print_json(const nlohmann::json& object) {
  if (json_sink()) return json_sink()(object);
  std::cout << object.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

void print_json_text(const std::string& json) { print_json(nlohmann::json::parse(json)); }

}  // namespace lyapkit::cli
