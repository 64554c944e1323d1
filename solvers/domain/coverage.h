// Coverage of an estimated stability region: its share of the exact (TRM) domain's area in
// the default box (SPEC §2, §4), or no figure with the reason when there is none to give.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "lib/gfl/params.h"
#include "lib/system.h"

namespace lyapkit {

// Area of the exact domain A of a 2-state scenario's post-fault SEP in the default TRM box
// (solvers/domain/trm.h; rad²/s for the built-in GFL, else the product of the two states'
// units); empty, with `note`, when TRM cannot resolve the domain (too near a saddle-node, too
// stiff) or does not apply to the scenario.
struct ExactArea {
  std::optional<double> area;
  std::string note;
};
ExactArea exact_domain_area(const FaultScenario& scenario);
// A process-wide record of exact areas by parameter point (or why there is none), for a process
// that asks for one point many times: `lyapkit serve` records each zubov answer's trm_area, and
// the computations it forks afterwards (one point's V at many degrees and φ) inherit the record.
// The domain is the post-fault stage's, so every parameter but Rf_ohm is the key. At most
// kExactAreaRecords points, the oldest dropped first; thread-safe (a fork must not overlap a
// record: the server does both under one lock).
inline constexpr std::size_t kExactAreaRecords = 256;
void record_exact_domain_area(const Params& params, const ExactArea& area);
// The recorded area of the built-in GFL model's domain at `params`, else exact_domain_area of
// its scenario (not recorded).
ExactArea recorded_exact_domain_area(const Params& params);

// region_area / exact area, in [0, 1]; empty, with `note`, when the exact area is unknown or
// the region's area exceeds it (then the region is not inside A and no share is claimed).
struct Coverage {
  std::optional<double> value;
  std::string note;
};
Coverage coverage(double region_area, const ExactArea& exact);

}  // namespace lyapkit
