// The ABLM result (solvers/gfl/ablm_report.h) is what `lyapkit ablm` prints, and says it is
// radical.
#include "solvers/gfl/ablm_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "lib/gfl/paper_reference.h"
#include "tests/report_check.h"

namespace lyapkit {
namespace {

using nlohmann::json;

const std::vector<std::string> kTimings = {"seconds "};

TEST(AblmReport, EachApproximationIsWhatAblmPrints) {
  const GflModel model{Params{}};
  const std::pair<AblmApproximation, const char*> cases[] = {
      {AblmApproximation::kRay, "ray"},
      {AblmApproximation::kTrapezoid, "trapezoid"},
      {AblmApproximation::kNone, "none"}};
  for (const auto& [approx, name] : cases) {
    const AblmResult r = ablm(model, approx, EcctOptions{});
    test::expect_cli_prints(to_json(r), report(r), std::string("ablm --approx ") + name, kTimings);
    const json j = json::parse(to_json(r));
    EXPECT_FALSE(j["conservative"].get<bool>()) << name;
    EXPECT_EQ(j["warning"], r.warning()) << name;
  }
}

TEST(AblmReport, TableViRowCarriesThePapersEstimate) {
  Params p;
  p.Rf_ohm = 3;
  const int k = paper::fault_index(p.Rf_ohm);
  ASSERT_GE(k, 0);
  const AblmResult r = ablm(GflModel(p), AblmApproximation::kRay, EcctOptions{});
  ASSERT_TRUE(r.paper_ecct);
  EXPECT_EQ(*r.paper_ecct, paper::kRayCct[static_cast<size_t>(k)]);
  EXPECT_EQ(json::parse(to_json(r))["paper_ecct"].get<double>(), *r.paper_ecct);
  test::expect_cli_prints(to_json(r), report(r), "ablm --rf 3", kTimings);
}

}  // namespace
}  // namespace lyapkit
