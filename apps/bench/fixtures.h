// The benchmarks' shared inputs, each made once: the built-in GFL converter of Table VI, its
// fault scenario, and the model files of models/.
#pragma once

#include <map>
#include <string>

#include "lib/gfl/gfl_system.h"
#include "symbolic/model/model_file.h"

namespace lyapkit::bench {

inline const GflModel& builtin() {
  static const GflModel model{Params{}};
  return model;
}

inline const FaultScenario& builtin_scenario() {
  static const FaultScenario scenario = gfl_scenario(builtin());
  return scenario;
}

// models/NAME.toml.
inline const ModelFile& model_file(const std::string& name) {
  static std::map<std::string, ModelFile> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache
             .emplace(name, ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/" + name +
                                            ".toml"))
             .first;
  return it->second;
}

}  // namespace lyapkit::bench
