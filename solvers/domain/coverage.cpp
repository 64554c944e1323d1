#include "solvers/domain/coverage.h"

#include <fmt/format.h>

#include <deque>
#include <map>
#include <mutex>
#include <vector>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/gfl/params.h"
#include "solvers/domain/trm.h"

namespace lyapkit {

namespace {

// The parameters the post-fault domain depends on (all but Rf_ohm), in param_table() order.
std::vector<double> domain_key(const Params& params) {
  std::vector<double> key;
  for (const ParamInfo& info : param_table())
    if (info.member != &Params::Rf_ohm) key.push_back(params.*info.member);
  return key;
}

struct AreaRecord {
  std::mutex mutex;
  std::map<std::vector<double>, ExactArea> areas;
  std::deque<std::vector<double>> order;  // oldest first
};

AreaRecord& area_record() {
  static AreaRecord record;
  return record;
}

}  // namespace

void record_exact_domain_area(const Params& params, const ExactArea& area) {
  AreaRecord& r = area_record();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<double> key = domain_key(params);
  if (r.areas.insert_or_assign(key, area).second) r.order.push_back(std::move(key));
  if (r.order.size() > kExactAreaRecords) {
    r.areas.erase(r.order.front());
    r.order.pop_front();
  }
}

ExactArea recorded_exact_domain_area(const Params& params) {
  {
    AreaRecord& r = area_record();
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.areas.find(domain_key(params));
    if (it != r.areas.end()) return it->second;
  }
  return exact_domain_area(gfl_scenario(GflModel(params)));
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
