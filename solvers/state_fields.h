// The JSON fields that name a model file's states in every result of it (SPEC §8): "states"
// (names) and "units" (each may be empty), in the order of the model's state vector.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lib/system.h"

namespace lyapkit {

inline void add_state_fields(nlohmann::json& j, const std::vector<StateInfo>& states) {
  nlohmann::json names = nlohmann::json::array(), units = nlohmann::json::array();
  for (const auto& s : states) {
    names.push_back(s.name);
    units.push_back(s.unit);
  }
  j["states"] = names;
  j["units"] = units;
}

// "name (unit), name, ..." of the banner lines (a state without a unit: its name alone).
inline std::string state_list_text(const std::vector<StateInfo>& states) {
  std::string text;
  for (const auto& s : states)
    text += (text.empty() ? "" : ", ") + s.name + (s.unit.empty() ? "" : " (" + s.unit + ")");
  return text;
}

}  // namespace lyapkit
