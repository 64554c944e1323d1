// What `lyapkit ablm` reports of the approximation-based Lyapunov method (SPEC §4, paper §IV.B;
// solvers/gfl/ablm.h): its closest-UEP level, estimated CCT against the real one, and the worst
// point where the function fails to decrease inside its own region; as one JSON object (to_json,
// the keys of `ablm --json`) or as text (report). Both approximations are radical (not
// conservative), and every report says so.
#pragma once

#include <string>

#include "solvers/gfl/ablm.h"

namespace lyapkit {

// Throws Error naming a field whose number is not finite.
std::string to_json(const AblmResult& r);
std::string report(const AblmResult& r);

}  // namespace lyapkit
