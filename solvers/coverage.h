// Coverage of an estimated stability region: its share of the exact (TRM) domain's area in
// the default box (SPEC §2, §4), or no figure with the reason when there is none to give.
#pragma once

#include <optional>
#include <string>

#include "lib/model.h"
#include "lib/system.h"

namespace lyapkit {

// Area of the exact domain A in the default TRM box (rad²/s); empty, with `note`, when TRM
// cannot resolve the domain (too near a saddle-node, too stiff).
struct ExactArea {
  std::optional<double> area;
  std::string note;
};
ExactArea exact_domain_area(const GflModel& model);
// The same for a 2-state scenario's post-fault SEP (solvers/trm.h; area in the product of the
// two states' units); empty, with `note`, also for a scenario TRM does not apply to.
ExactArea exact_domain_area(const FaultScenario& scenario);

// region_area / exact area, in [0, 1]; empty, with `note`, when the exact area is unknown or
// the region's area exceeds it (then the region is not inside A and no share is claimed).
struct Coverage {
  std::optional<double> value;
  std::string note;
};
Coverage coverage(double region_area, const ExactArea& exact);

}  // namespace lyapkit
