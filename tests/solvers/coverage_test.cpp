// Coverage against the exact (TRM) domain (solvers/domain/coverage.h): the share of its area,
// refused when the region is larger, and the record of areas by parameter point that `lyapkit
// serve` keeps (every parameter but the fault resistance is the key).
#include "solvers/domain/coverage.h"

#include <gtest/gtest.h>

#include "lib/gfl/gfl_system.h"
#include "lib/gfl/model.h"
#include "solvers/domain/trm.h"

namespace lyapkit {
namespace {

TEST(Coverage, IsTheShareOfTheExactAreaAndRefusesALargerRegion) {
  const ExactArea exact{200.0, ""};
  EXPECT_DOUBLE_EQ(coverage(50.0, exact).value.value(), 0.25);
  EXPECT_FALSE(coverage(250.0, exact).value);
  EXPECT_NE(coverage(250.0, exact).note.find("exceeds"), std::string::npos);
  EXPECT_FALSE(coverage(1.0, ExactArea{std::nullopt, "why"}).value);
}

TEST(Coverage, RecordedAreaIsFoundForItsPointWhateverTheFaultResistance) {
  Params recorded;
  recorded.Xc = 0.3;
  // A value TRM never gives, so that finding it proves the record was used.
  record_exact_domain_area(recorded, {123.5, ""});
  Params other_fault = recorded;
  other_fault.Rf_ohm = 3.0;  // the post-fault domain does not depend on R_f
  EXPECT_EQ(recorded_exact_domain_area(recorded).area, 123.5);
  EXPECT_EQ(recorded_exact_domain_area(other_fault).area, 123.5);
  // Another point is computed: TRM's own area there.
  Params other_point = recorded;
  other_point.Ki = 110.0;
  EXPECT_EQ(recorded_exact_domain_area(other_point).area,
            trm(gfl_scenario(GflModel(other_point))).area());
  // A point whose domain TRM cannot resolve is recorded with the reason.
  Params unresolved;
  unresolved.Xc = 0.31;
  record_exact_domain_area(unresolved, {std::nullopt, "not resolved"});
  const ExactArea again = recorded_exact_domain_area(unresolved);
  EXPECT_FALSE(again.area);
  EXPECT_EQ(again.note, "not resolved");
}

TEST(Coverage, RecordKeepsTheNewestPointsOnly) {
  Params first;
  first.Xc = 0.25;
  record_exact_domain_area(first, {1.0, ""});
  for (std::size_t k = 0; k < kExactAreaRecords; ++k) {
    Params p;
    p.Ki = 50.0 + static_cast<double>(k) * 0.1;
    record_exact_domain_area(p, {2.0, ""});
  }
  // The oldest point has been dropped: its area is TRM's again.
  EXPECT_EQ(recorded_exact_domain_area(first).area, trm(gfl_scenario(GflModel(first))).area());
}

}  // namespace
}  // namespace lyapkit
