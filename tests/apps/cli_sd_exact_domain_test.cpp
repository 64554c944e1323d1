// `sd` on the exact domain (issue 21, item 4): no strict ω_cr above a line on which a simulated
// state loses synchronism, however thin its LOS arc; X_c = 0.3 resolves; a too small trace box
// is widened by sd itself. The truth is the simulated fate of single states (classify), not
// the traced domain.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lib/units.h"
#include "solvers/flow/classify.h"
#include "tests/apps/bounded_run.h"
#include "tests/flow_fixtures.h"
#include "tests/table_vi.h"

namespace lyapkit::test {
namespace {

using nlohmann::json;

Outcome simulate(const GflModel& model, double delta, double omega) {
  return test::classify_post_fault(model, {delta, omega});
}

// LOS states among n evenly spaced states over one 2π period of the line ω = omega.
int los_on_line(const GflModel& model, double omega, int n) {
  int los = 0;
  for (int k = 0; k < n; ++k)
    los += !simulate(model, model.sep_delta() - kPi + 2 * kPi * (k + 0.5) / n, omega).settled;
  return los;
}

TEST(CliSdExactDomain, NoStrictOmegaCrAboveALineWithASimulatedLosState) {
  const GflModel model = model_with_xc(0.31);
  // The state: the centre of the LOS arc [-2.2926808, -2.2926805] rad of ω = -36 rad/s.
  EXPECT_FALSE(simulate(model, -2.29268065, -36.0).settled);

  const json j = run_json("sd --set Xc=0.31 --json");
  ASSERT_TRUE(j["thin_los_arcs"].is_array());
  const double thin = j["thin_los_width"].get<double>();
  // The lowest line on which one of the reported arcs' centres loses synchronism when we
  // simulate it ourselves.
  double lowest = std::numeric_limits<double>::infinity();
  int simulated_los = 0;
  for (const json& a : j["thin_los_arcs"]) {
    const double omega = a["omega"].get<double>(), delta = a["delta"].get<double>();
    EXPECT_LT(a["width"].get<double>(), thin);
    EXPECT_NEAR(delta, 0.5 * (a["lo"].get<double>() + a["hi"].get<double>()), 1e-12);
    // Excluded only on simulated evidence: its centre was simulated and settled.
    if (!a["counted"].get<bool>()) {
      EXPECT_TRUE(a["simulated"].get<bool>()) << omega;
      EXPECT_TRUE(a["settled"].get<bool>()) << omega;
    }
    if (!simulate(model, delta, omega).settled) {
      ++simulated_los;
      lowest = std::min(lowest, omega);
    }
  }
  for (const json& w : j["los_witnesses"])
    if (!simulate(model, w["delta"].get<double>(), w["omega"].get<double>()).settled)
      lowest = std::min(lowest, w["omega"].get<double>());
  EXPECT_GT(simulated_los, 0);
  // The thin LOS band reaches the line and below.
  ASSERT_LE(lowest, -36.0);
  if (!j["omega_cr"].is_null()) {
    EXPECT_LT(j["omega_cr"].get<double>(), lowest);
  } else {
    // No strict ω_cr: the bracket's upper side is the lowest scanned line, which has LOS.
    ASSERT_TRUE(j["omega_cr_bracket"][0].is_null());
    EXPECT_EQ(j["omega_cr_bracket"][1].get<double>(), j["los_fraction"][0][0].get<double>());
    EXPECT_GT(j["los_fraction"][0][1].get<double>(), 0.0);
  }
  // The practical figure stays separate and is a number here (thin arcs hold < 1% of a line).
  EXPECT_TRUE(j["omega_cr_practical"].is_number());
}

TEST(CliSdExactDomain, Xc030Resolves) {
  // Today's failure: the traced +1 branches converge onto the rotating orbit, and sd ran out of
  // its simulation budget after 12 s (exit 1).
  const BoundedRun b = run_lyapkit_bounded("sd --set Xc=0.3 --json");
  ASSERT_EQ(b.run.status, 0) << b.run.err;
  const json j = json::parse(b.run.out);
  ASSERT_TRUE(j["omega_cr"].is_number());
  ASSERT_TRUE(j["omega_cr_bracket"][0].is_number() && j["omega_cr_bracket"][1].is_number());
  const double a = j["omega_cr_bracket"][0].get<double>(), top = j["omega_cr_bracket"][1];
  EXPECT_LE(top - a, 1e-3 + 1e-12);
  // By simulation: no LOS state on lines below the bracket, one on a line above it (the LOS
  // arc opens from zero width at ω_cr, so the line is taken 0.5 rad/s higher).
  const GflModel model = model_with_xc(0.3);
  constexpr int kStates = 360;
  for (double w : {a - 0.5, -10.0, -30.0})
    EXPECT_EQ(los_on_line(model, w, kStates), 0) << "LOS below omega_cr, omega = " << w;
  EXPECT_GT(los_on_line(model, top + 0.5, kStates), 0) << "no LOS just above omega_cr";
  EXPECT_GT(j["area"].get<double>(), 0.0);
  // Branches that reach the rotating orbit say so.
  int on_orbit = 0;
  for (const json& c : j["boundary_curves"]) on_orbit += c.value("end", std::string()) == "orbit";
  EXPECT_EQ(on_orbit, 2);
}

TEST(CliSdExactDomain, ATooSmallTraceBoxIsWidenedBySd) {
  // Without a margin the branches leave the trace box on the box's own edge and would come back
  // (issue 21: `sd` failed or answered for a box too small); sd retraces wider, and the answer
  // is the default margins'.
  const json wide = run_json("sd --json");
  const json none = run_json("sd --trace-margin 0 --json");
  EXPECT_NEAR(none["area"].get<double>(), wide["area"].get<double>(),
              1e-6 * wide["area"].get<double>());
  EXPECT_NEAR(none["omega_cr_practical"].get<double>(), wide["omega_cr_practical"].get<double>(),
              1e-3);  // the bisection's tolerance
  EXPECT_EQ(none["omega_cr"], wide["omega_cr"]);
  // A box of ω in [-80, 80] rad/s: the -1 branches leave the default trace box through its δ
  // edge at about -60 rad/s; sd follows them. Its LOS fractions agree with simulation.
  const json tall = run_json("sd --omega-lo -80 --omega-hi 80 --json");
  const GflModel model(Params{});
  constexpr int kStates = 360;
  int compared = 0;
  for (const json& l : tall["los_fraction"]) {
    const double omega = l[0].get<double>();
    if (std::abs(omega + 70.0) > 0.25 && std::abs(omega - 60.0) > 0.25) continue;
    ++compared;
    const double share = static_cast<double>(los_on_line(model, omega, kStates)) / kStates;
    EXPECT_NEAR(l[1].get<double>(), share, 2.0 / kStates) << omega;  // one state per arc end
  }
  EXPECT_EQ(compared, 2);
}

}  // namespace
}  // namespace lyapkit::test
