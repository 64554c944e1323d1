#include "apps/explorer/offered_options.h"

#include <algorithm>
#include <map>

#include "lib/error.h"

namespace lyapkit::explorer {

namespace {

using Table = std::map<std::string, std::vector<OfferedOption>>;

// Every command's options as in its register_* (apps/cli/cmd_*.cpp): those taking a value, then
// the flags. `model` and `set` are every command's but `models`'.
Table build_table() {
  struct Names {
    std::vector<std::string> values, flags;
  };
  const std::map<std::string, Names> names = {
      {"model", {}},
      {"models", {}},
      {"sd",
       {{"delta-left", "delta-right", "omega-lo", "omega-hi", "trace-margin", "step",
         "los-tolerance", "box", "samples", "t-max"},
        {}}},
      {"zubov",
       {{"degree", "degrees", "phi", "rf", "form", "rays", "phi-terms", "t-max"},
        {"exact", "double", "tune-phi", "uncertified"}}},
      {"ablm", {{"approx", "rf", "t-max"}, {}}},
      {"atrm", {{"v0", "k0", "degrees", "rf", "margin", "t-max"}, {}}},
      {"simulate",
       {{"reset", "fault-duration", "fault-start", "t-end", "lvrt", "limiter", "omega-reset",
         "lvrt-k", "lvrt-imax", "lvrt-ramp", "lvrt-threshold", "f-max", "f-min", "dt", "degree",
         "phi", "rays", "from"},
        {"uncertified"}}},
      {"codegen",
       {{"method", "degree", "phi", "v0", "k0", "degrees", "margin", "rf", "rays", "lang",
         "precision", "name", "scheme"},
        {"double", "no-wrap", "uncertified"}}},
  };
  Table out;
  for (const auto& [command, list] : names) {
    std::vector<OfferedOption>& offered = out[command];
    if (command != "models") offered = {{"model", false}, {"set", false}};
    for (const std::string& name : list.values) offered.push_back({name, false});
    for (const std::string& name : list.flags) offered.push_back({name, true});
    std::sort(offered.begin(), offered.end(),
              [](const OfferedOption& a, const OfferedOption& b) { return a.name < b.name; });
  }
  return out;
}

const Table& table() {
  static const Table options = build_table();
  return options;
}

}  // namespace

const std::vector<std::string>& api_commands() {
  static const std::vector<std::string> names = {"model", "models", "sd",       "zubov",
                                                 "ablm",  "atrm",   "simulate", "codegen"};
  return names;
}

const std::vector<OfferedOption>& offered_options(const std::string& command) {
  const auto it = table().find(command);
  LYAPKIT_ASSERT(it != table().end());
  return it->second;
}

}  // namespace lyapkit::explorer
