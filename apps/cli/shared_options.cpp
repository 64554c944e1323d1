#include "apps/cli/shared_options.h"

#include <fmt/format.h>

#include <algorithm>

#include "apps/cli/common.h"
#include "lib/atomic_file.h"
#include "lib/error.h"

namespace lyapkit::cli {

std::vector<std::string> given_options(const CLI::App& command) {
  std::vector<std::string> given;
  for (const auto* option : command.get_options())
    if (option->count() > 0) given.push_back(option->get_name());
  return given;
}

bool was_given(const std::vector<std::string>& given, const std::string& name) {
  return std::find(given.begin(), given.end(), name) != given.end();
}

void refuse_gfl_only_options(const char* command, const std::vector<std::string>& given,
                             const std::vector<std::string>& gfl_only, const std::string& model) {
  for (const auto& name : given)
    if (was_given(gfl_only, name))
      throw Error(fmt::format(
          "{}: {} is an option of the built-in GFL model, not of --model {} (set parameters "
          "with --set KEY=VALUE)",
          command, name, model));
}

std::vector<double> gfl_phi(const std::vector<double>& phi, const char* command) {
  if (phi.size() != 3) throw Error(fmt::format("{}: --phi takes three numbers q0,q1,q2", command));
  return phi;
}

void refuse_json_on_stdout(const char* command, bool json, const std::string& out,
                           const char* what) {
  if (json && names_stdout(out))
    throw Error(fmt::format(
        "{}: --out {} is stdout, where --json prints its object; write the {} to a file", command,
        out, what));
}

void add_method_options(CLI::App& command, std::vector<double>& phi, std::vector<double>& v0,
                        std::optional<double>& k0) {
  add_number_list_option(command, "--phi", phi,
                         "Zubov phi = q0 x1^2 + q1 x1 x2 + q2 x2^2, as q0,q1,q2");
  add_number_list_option(command, "--v0", v0,
                         "ATRM start V0 = a x1^2 + b x1 x2 + c x2^2, as a,b,c");
  add_number_option(command, "--k0", k0, "ATRM level of the start region {V0 <= k0}");
}

void add_t_max_option(CLI::App& command, std::optional<double>& t_max) {
  add_number_option(command, "--t-max", t_max,
                    "Longest fault duration of the eCCT and real-CCT searches, s (default 2)");
}

}  // namespace lyapkit::cli
