// The three stability-domain forms of Fig. 2 (SPEC §2): strict ω_cr at X_c = 0.24, only a
// practical one at 0.36 (a thin LOS band crosses every negative-ω line), none at 0.6.
// Every claim is checked against direct simulation.
#include "solvers/domain/omega_cr.h"

#include <gtest/gtest.h>

#include "lib/gfl/gfl_system.h"
#include "lib/units.h"
#include "solvers/flow/classify.h"
#include "tests/flow_fixtures.h"

namespace lyapkit {
namespace {

struct Case {
  GflModel model;
  StabilityDomain domain;
  OmegaCrResult cr;
};

Case run(double xc) {
  Params p;
  p.Xc = xc;
  GflModel model(p);
  StabilityDomain domain = trm(gfl_scenario(model));
  OmegaCrResult cr = omega_cr(domain);
  return {model, domain, cr};
}

Outcome simulate(const GflModel& model, const Vec2& x) {
  return test::classify_post_fault(model, x);
}

// Simulated LOS share of `n` evenly spaced states over one 2π period on the line ω.
int los_count_on_line(const GflModel& model, double omega, int n) {
  int los = 0;
  for (int k = 0; k < n; ++k)
    los += !simulate(model, {model.sep_delta() + 2 * kPi * k / n, omega}).settled;
  return los;
}

TEST(OmegaCr, StrongGridHasStrictOmegaCr) {
  const Case c = run(0.24);
  ASSERT_TRUE(c.cr.strict.has_value());
  ASSERT_TRUE(c.cr.strict_bracket[1].has_value());
  EXPECT_LE(*c.cr.strict_bracket[1] - *c.cr.strict_bracket[0], 1e-3 + 1e-12);
  // Below ω_cr every state settles on some SEP; just above it an LOS state exists.
  for (double w : {*c.cr.strict - 0.5, -10.0, -30.0})
    EXPECT_EQ(los_count_on_line(c.model, w, 120), 0) << w;
  const LineLos above = line_los(c.domain, *c.cr.strict_bracket[1] + 0.5);
  ASSERT_GT(above.fraction, 0.0);
  ASSERT_GT(above.widest_gap, 1e-2);  // wide enough for a plain simulation to land in it
  EXPECT_FALSE(simulate(c.model, {above.gap_center, above.omega}).settled);
}

TEST(OmegaCr, MediumGridHasThinLosBandOnEveryNegativeLine) {
  const Case c = run(0.36);
  EXPECT_FALSE(c.cr.strict.has_value());
  ASSERT_TRUE(c.cr.strict_bracket[1].has_value());  // the line that proves it
  ASSERT_TRUE(c.cr.practical.has_value());
  EXPECT_LT(*c.cr.practical, 0.0);
  for (const LineLos& l : c.cr.lines) {
    if (l.omega >= 0) break;
    EXPECT_GT(l.fraction, 0.0) << l.omega;
    EXPECT_GT(l.widest_gap, 5e-4) << l.omega;
    // SPEC: about 1e-3 to 1e-2 rad wide; it widens as ω rises toward 0.
    if (l.omega <= -2 * kPi) {
      EXPECT_LT(l.widest_gap, 2e-2) << l.omega;
    }
    if (l.omega < *c.cr.practical) {
      EXPECT_LT(l.fraction, 0.01) << l.omega;
    }
  }
  // The band is real: its centre loses synchronism, its two sides settle on neighbouring SEPs.
  const LineLos line = line_los(c.domain, -20.0);
  EXPECT_FALSE(simulate(c.model, {line.gap_center, -20.0}).settled);
  const Outcome left = simulate(c.model, {line.gap_center - line.widest_gap, -20.0});
  const Outcome right = simulate(c.model, {line.gap_center + line.widest_gap, -20.0});
  ASSERT_TRUE(left.settled && right.settled);
  EXPECT_EQ(right.sep_index, left.sep_index + 1);
  // A coarse δ grid misses it: 60 states per period all settle.
  EXPECT_EQ(los_count_on_line(c.model, -20.0, 60), 0);
}

TEST(OmegaCr, WeakGridHasNone) {
  const Case c = run(0.6);
  EXPECT_FALSE(c.cr.strict.has_value());
  EXPECT_FALSE(c.cr.practical.has_value());
  ASSERT_TRUE(c.cr.practical_bracket[1].has_value());
  const LineLos lowest = c.cr.lines.front();
  EXPECT_GT(lowest.fraction, 0.01);
  EXPECT_FALSE(simulate(c.model, {lowest.gap_center, lowest.omega}).settled);
  // Trajectory 5 of Fig. 2 starts at (5.5, −25) and is unstable.
  EXPECT_FALSE(simulate(c.model, {5.5, -25.0}).settled);
}

}  // namespace
}  // namespace lyapkit
