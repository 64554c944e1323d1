// What `lyapkit model` reports: the description of a model, as one JSON object (to_json, the
// keys of `model --json`) or as text (report). For the built-in GFL converter its three stages,
// equilibria, switching jump and SCR (SPEC §1); for a model file its stages, equilibria (the
// fault stage's by Newton from the pre-fault one) and the eigenvalues there (SPEC §8).
#pragma once

#include <string>

#include "lib/gfl/model.h"
#include "symbolic/model/model_file.h"

namespace lyapkit {

// Throw Error naming a field whose number is not finite.
std::string to_json(const GflModel& model);
std::string to_json(const ModelFile& file);
std::string report(const GflModel& model);
std::string report(const ModelFile& file);

}  // namespace lyapkit
