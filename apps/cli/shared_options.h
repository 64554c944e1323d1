// What the commands read, check and register the same way: the options given, the built-in
// GFL's options refused with --model, the GFL's three-number φ, --json
// with --out on stdout, and the options the methods (zubov, atrm, certify, codegen) share.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lyapkit::cli {

// The names of the options given on the command line (after parsing).
std::vector<std::string> given_options(const CLI::App& command);
// Whether `name` is among `given`.
bool was_given(const std::vector<std::string>& given, const std::string& name);

// Throws Error "COMMAND: NAME is an option of the built-in GFL model, not of --model MODEL (set
// parameters with --set KEY=VALUE)" for the first of `given` that is in `gfl_only`.
void refuse_gfl_only_options(const char* command, const std::vector<std::string>& given,
                             const std::vector<std::string>& gfl_only, const std::string& model);

// --phi of the built-in GFL: q0,q1,q2; throws Error "COMMAND: --phi takes three numbers
// q0,q1,q2" otherwise.
std::vector<double> gfl_phi(const std::vector<double>& phi, const char* command);

// Throws Error "COMMAND: --out OUT is stdout, where --json prints its object; write the WHAT to a
// file" when --json and --out name stdout together.
void refuse_json_on_stdout(const char* command, bool json, const std::string& out,
                           const char* what);

// --phi, --v0 and --k0 of the methods (certify, codegen), with their help lines.
void add_method_options(CLI::App& command, std::vector<double>& phi, std::vector<double>& v0,
                        std::optional<double>& k0);

// --t-max S: the longest fault duration of the eCCT and real-CCT searches (zubov, atrm, certify).
void add_t_max_option(CLI::App& command, std::optional<double>& t_max);

}  // namespace lyapkit::cli
