// What the explorer's API offers (issue 22): per command, the options a request may give, by
// the CLI's own names without dashes, each a value option or a flag. Nothing else reaches a
// command: no option that names a file on the server (config, out, svg, csv, trace) and none
// the API sets itself (json, progress, help).
#pragma once

#include <string>
#include <vector>

namespace lyapkit::explorer {

struct OfferedOption {
  std::string name;  // "degree": given to the command as --degree=VALUE
  bool flag;         // true: given as --name, and the request's value must be empty
};

// The commands the API runs: model, models, sd, zubov, ablm, atrm, simulate, codegen.
const std::vector<std::string>& api_commands();

// The options `command` (one of api_commands()) offers, sorted by name.
const std::vector<OfferedOption>& offered_options(const std::string& command);

}  // namespace lyapkit::explorer
