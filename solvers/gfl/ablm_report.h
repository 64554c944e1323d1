// The approximation-based Lyapunov method of the built-in GFL converter (SPEC §4, paper §IV.B):
// its closest-UEP level, estimated CCT against the real one, and where the function fails to
// decrease inside its own region; what `lyapkit ablm` reports, as one JSON object (to_json, the
// keys of `ablm --json`) or as text (report). Both approximations are radical (not
// conservative), and every report says so.
#pragma once

#include <optional>
#include <string>

#include "lib/gfl/model.h"
#include "solvers/flow/ecct.h"
#include "solvers/gfl/ablm.h"
#include "solvers/level/lyapunov_check.h"

namespace lyapkit {

struct AblmResult {
  AblmApproximation approximation = AblmApproximation::kRay;
  double rf_ohm = 0;
  double c = 0;            // rad²/s², the level of the closest UEP
  double closest_uep = 0;  // rad
  EcctResult ecct;
  // Worst point of {V < c} where V̇ > 0 (negative damping, §IV.A); empty when there is none.
  std::optional<LyapunovViolation> violation;
  // The paper's eCCT (Table II) for a Table VI system at one of its fault resistances.
  std::optional<double> paper_ecct;
  double seconds = 0;
  // Why the estimate is not to be trusted: radical (ray, trapezoid), or not a Lyapunov function
  // (none, the plain energy function).
  const char* warning() const;
};

// The ABLM function of the post-fault stage, its level c, eCCT and real CCT. Throws Error as
// ecct for invalid options.
AblmResult ablm(const GflModel& model, AblmApproximation approximation, const EcctOptions& options);

// Throws Error naming a field whose number is not finite.
std::string to_json(const AblmResult& r);
std::string report(const AblmResult& r);

}  // namespace lyapkit
