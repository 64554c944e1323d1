// Thin LOS arcs (issue 21, item 4): every LOS arc the tracing finds counts for the strict ω_cr,
// however thin; a thin arc is reported with the simulated fate of its centre and excluded only
// when that settles. Checked against simulations of single states (classify).
#include <gtest/gtest.h>

#include <cmath>

#include "lib/gfl/gfl_system.h"
#include "lib/units.h"
#include "solvers/domain/omega_cr.h"
#include "solvers/flow/classify.h"
#include "tests/flow_fixtures.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

using test::model_with_xc;

bool settles(const GflModel& model, double delta, double omega) {
  return test::classify_post_fault(model, {delta, omega}).settled;
}

TEST(OmegaCrThinArcs, ThinLosArcsAtXc031CountAndAreReported) {
  // At X_c = 0.31 a band of LOS about 1e-7 rad wide crosses the negative lines (issue 21: the
  // line -36 rad/s has five LOS arcs, 9.3e-7 rad in all); it was dropped as tracing error.
  const GflModel model = model_with_xc(0.31);
  const StabilityDomain domain = trm(gfl_scenario(model));
  const LineLos line = line_los(domain, -36.0);
  ASSERT_FALSE(line.thin_arcs.empty());
  double counted_width = 0;
  int losing = 0;
  for (const ThinLosArc& a : line.thin_arcs) {
    EXPECT_LT(a.hi - a.lo, 1e-6);
    ASSERT_TRUE(a.centre.has_value());  // few arcs: every centre simulated
    EXPECT_EQ(a.counted(), !a.centre->settled);
    if (!a.counted()) continue;
    counted_width += a.hi - a.lo;
    // Our own simulation of the centre agrees that it loses synchronism.
    losing += !settles(model, 0.5 * (a.lo + a.hi), -36.0);
  }
  EXPECT_GT(losing, 0);
  EXPECT_NEAR(line.fraction, counted_width / (2 * kPi), 1e-15);
  EXPECT_GT(line.fraction, 0.0);

  // So no strict ω_cr is claimed at or above a line with a simulated LOS state.
  const OmegaCrResult cr = omega_cr(domain);
  if (cr.strict) {
    EXPECT_LT(*cr.strict, -36.0);
    for (const LineLos& l : cr.lines)
      for (const ThinLosArc& a : l.thin_arcs) {
        if (a.counted()) {
          EXPECT_GT(l.omega, *cr.strict);
        }
      }
  }
  ASSERT_TRUE(cr.practical.has_value());  // the practical figure stays: the band is < 1%
}

TEST(OmegaCrThinArcs, ZeroWidthMakesNoArcThinAndEveryLosArcCounts) {
  const StabilityDomain domain = trm(gfl_scenario(model_with_xc(0.31)));
  const LineLos thin = line_los(domain, -36.0), plain = line_los(domain, -36.0, 0.0);
  EXPECT_TRUE(plain.thin_arcs.empty());
  EXPECT_GE(plain.fraction, thin.fraction);  // nothing excluded
  EXPECT_GT(plain.fraction, 0.0);
}

}  // namespace
}  // namespace lyapkit
