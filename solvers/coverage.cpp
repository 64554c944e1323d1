#include "solvers/coverage.h"

#include <fmt/format.h>

#include "lib/error.h"
#include "solvers/trm.h"

namespace lyapkit {

ExactArea exact_domain_area(const GflModel& model) {
  try {
    return {trm(model).area(), ""};
  } catch (const Error& e) {
    return {std::nullopt, e.what()};
  }
}

ExactArea exact_domain_area(const FaultScenario& scenario) {
  try {
    return {trm(scenario).area(), ""};
  } catch (const Error& e) {
    return {std::nullopt, e.what()};
  }
}

Coverage coverage(double region_area, const ExactArea& exact) {
  if (!exact.area) return {std::nullopt, "no coverage: " + exact.note};
  if (!(*exact.area > 0))
    return {std::nullopt, "no coverage: the exact domain's area is not resolved (0 rad^2/s)"};
  const double share = region_area / *exact.area;
  if (!(share >= 0 && share <= 1))
    return {std::nullopt,
            fmt::format("no coverage: the region's area {:.4g} rad^2/s exceeds the exact "
                        "domain's {:.4g} rad^2/s, so the region is not inside it",
                        region_area, *exact.area)};
  return {share, ""};
}

}  // namespace lyapkit
