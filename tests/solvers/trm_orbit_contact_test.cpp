// TRM near the homoclinic transition of the rotating orbit (issue 21: `sd --set Xc=0.3` ran out
// of its simulation budget) and in a trace box too small for the box: the domain resolves, and
// its membership and LOS shares agree with simulations of single states.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lib/gfl/gfl_system.h"
#include "lib/units.h"
#include "solvers/domain/omega_cr.h"
#include "solvers/domain/trm.h"
#include "solvers/flow/classify.h"
#include "tests/flow_fixtures.h"
#include "tests/table_vi.h"
#include "tests/traced_membership.h"

namespace lyapkit {
namespace {

using test::model_with_xc;

Outcome simulate(const GflModel& model, const Vec2& x) {
  return test::classify_post_fault(model, x);
}

// Simulated LOS share of n evenly spaced states over one 2π period of the line ω.
double simulated_los_share(const GflModel& model, double omega, int n) {
  int los = 0;
  for (int k = 0; k < n; ++k)
    los += !simulate(model, {model.sep_delta() - kPi + 2 * kPi * (k + 0.5) / n, omega}).settled;
  return static_cast<double>(los) / n;
}

TEST(TrmOrbitContact, BranchesWindingOntoTheRotatingOrbitAtXc030) {
  // The +1 branches wind onto the repelling rotating orbit, 25-80x closer each turn; their later
  // turns fell within the tracing error of the orbit, and every line above 15 rad/s was bisected
  // by simulation. They now stop on it, and the domain resolves.
  const GflModel model = model_with_xc(0.3);
  const StabilityDomain domain = trm(gfl_scenario(model));
  int on_orbit = 0;
  for (const ManifoldBranch& b : domain.boundary())
    on_orbit += b.end == ManifoldBranch::End::kOrbit;
  EXPECT_EQ(on_orbit, 2);
  EXPECT_GT(domain.area(), 0.0);  // threw "more than 10000 trajectories to simulate"
  // Lines that cut the orbit: the LOS share matches simulation to one state per arc end.
  constexpr int kStates = 720;
  for (double omega : {17.0, 25.0}) {
    const LineLos line = line_los(domain, omega);
    EXPECT_NEAR(line.fraction, simulated_los_share(model, omega, kStates), 2.0 / kStates) << omega;
  }
  // Membership against simulation away from the traced curves (0.05 rad, ω scaled by 1/10).
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> delta(model.sep_delta() - 2 * kPi,
                                               model.sep_delta() + 2 * kPi);
  std::uniform_real_distribution<double> omega(-30.0, 30.0);
  const int inside = test::expect_membership_away_from_curves(
      domain, rng, delta, omega, 200, 0.05, true, [&](const Vec2& x) {
        const Outcome o = simulate(model, x);
        return o.settled && o.sep_index == 0;
      });
  EXPECT_GT(inside, 10);
  EXPECT_LT(inside, 190);
}

TEST(TrmOrbitContact, ATraceBoxTooSmallForTheBoxIsWidened) {
  // ω in [-80, 80] rad/s: the -1 branches leave the default trace box through its δ edge near
  // -60 rad/s, inside the box's lines. trm retraces wider; the result is that of margins chosen
  // wide by hand.
  const GflModel model(Params{});
  TrmOptions tall;
  tall.omega_lo = -80;
  tall.omega_hi = 80;
  TrmOptions by_hand = tall;
  by_hand.trace_margin_delta = 100;
  by_hand.trace_margin_omega = 60;
  const StabilityDomain a = trm(gfl_scenario(model), tall), b = trm(gfl_scenario(model), by_hand);
  EXPECT_LT(a.trace_box().delta_hi - a.box().delta_hi, 100.0 + 1e-9);
  EXPECT_GT(a.trace_box().delta_hi - a.box().delta_hi, tall.trace_margin_delta);
  EXPECT_EQ(a.lines_missing_crossings(64), 0);
  EXPECT_NEAR(a.area(), b.area(), 1e-6 * b.area());
  for (double omega : {-75.0, -65.0}) {
    const double fa = line_los(a, omega).fraction, fb = line_los(b, omega).fraction;
    EXPECT_NEAR(fa, fb, 1e-6) << omega;
  }
  // Without any margin the branches stop on the box's own edge; trm widens to the defaults.
  TrmOptions bare;
  bare.trace_margin_delta = bare.trace_margin_omega = 0;
  const StabilityDomain c = trm(gfl_scenario(model), bare), d = trm(gfl_scenario(model));
  EXPECT_NEAR(c.area(), d.area(), 1e-6 * d.area());
}

}  // namespace
}  // namespace lyapkit
