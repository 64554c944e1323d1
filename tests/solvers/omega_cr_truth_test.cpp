// ω_cr and the LOS witnesses against an independent simulation (issue 9, part 1): each test
// integrates eq. (3) of the post-fault stage itself (fixed-step RK4, not the library's
// integrator or classifier) and checks the library's claims: every reported LOS witness loses
// synchronism, and the strict ω_cr bracket lies where direct line scans put it.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <vector>

#include "lib/gfl/gfl_system.h"
#include "lib/units.h"
#include "solvers/domain/omega_cr.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

using test::table_vi_with;

// Fate of (δ0, ω0) under dδ/dt = ω, dω/dt = P_m − P_e sin(δ − θ1) − D cos(δ − θ1) ω (eq. 3).
struct IndependentFate {
  bool settled = false;
  int slips = 0;  // whole 2π turns of δ from δ0 at the end
};

IndependentFate rk4_fate(const GflModel& model, double delta0, double omega0) {
  const StageModel& s = model.stage(Stage::kPostFault);
  auto f = [&s](double d, double w, double& dd, double& dw) {
    dd = w;
    dw = s.Pm - s.Pe * std::sin(d - s.theta1) - s.D * std::cos(d - s.theta1) * w;
  };
  const double sep = model.sep_delta();
  const double omega_n = std::sqrt(s.Pe * std::cos(sep - s.theta1));
  constexpr double kStep = 5e-4;     // s; RK4 error far below the 1e-3 rad bands' width
  constexpr double kHorizon = 60.0;  // s, SPEC §2's LOS time
  constexpr int kSlipLimit = 12;     // SPEC §2's LOS slip count
  constexpr double kCapture = 1e-2;  // rad (and ·ω_n rad/s): deep inside a SEP's basin
  double d = delta0, w = omega0;
  for (double t = 0; t < kHorizon; t += kStep) {
    double k1d, k1w, k2d, k2w, k3d, k3w, k4d, k4w;
    f(d, w, k1d, k1w);
    f(d + 0.5 * kStep * k1d, w + 0.5 * kStep * k1w, k2d, k2w);
    f(d + 0.5 * kStep * k2d, w + 0.5 * kStep * k2w, k3d, k3w);
    f(d + kStep * k3d, w + kStep * k3w, k4d, k4w);
    d += kStep / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
    w += kStep / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
    const double k = std::round((d - sep) / (2 * kPi));
    const int slips = static_cast<int>(std::trunc((d - delta0) / (2 * kPi)));
    if (std::abs(d - sep - 2 * kPi * k) < kCapture && std::abs(w) < kCapture * omega_n)
      return {true, slips};
    if (std::abs(d - sep) > 2 * kPi * kSlipLimit) return {false, slips};
  }
  return {false, static_cast<int>(std::trunc((d - delta0) / (2 * kPi)))};
}

OmegaCrResult scan(const GflModel& model) { return omega_cr(trm(gfl_scenario(model))); }

class LosWitnesses : public ::testing::TestWithParam<std::pair<double Params::*, double>> {};

TEST_P(LosWitnesses, EveryWitnessLosesSynchronismWhenSimulated) {
  const GflModel model = table_vi_with(GetParam().first, GetParam().second);
  const OmegaCrResult cr = scan(model);
  int witnesses = 0;
  for (const LineLos& l : cr.lines) {
    if (!l.witness) continue;
    ++witnesses;
    EXPECT_FALSE(l.witness->settled) << l.omega;  // the library's own simulation agrees ...
    const IndependentFate fate = rk4_fate(model, l.gap_center, l.omega);  // ... and ours
    EXPECT_FALSE(fate.settled) << "witness (" << l.gap_center << ", " << l.omega << ") settles";
    EXPECT_GE(std::abs(fate.slips), 10) << l.omega;
  }
  EXPECT_GT(witnesses, 0);  // each case has LOS somewhere
}

INSTANTIATE_TEST_SUITE_P(Issue9Cases, LosWitnesses,
                         ::testing::Values(std::make_pair(&Params::Ki, 50.0),
                                           std::make_pair(&Params::Xc, 0.24),
                                           std::make_pair(&Params::Xc, 0.36),
                                           std::make_pair(&Params::Xc, 0.6)));

// LOS states found among `n` evenly spaced states over one 2π period of the line ω = omega.
int los_on_line(const GflModel& model, double omega, int n) {
  int los = 0;
  for (int k = 0; k < n; ++k)
    los += !rk4_fate(model, model.sep_delta() - kPi + 2 * kPi * (k + 0.5) / n, omega).settled;
  return los;
}

// The strict ω_cr lies in (lo, hi) rad/s, and its bracket [a, b] matches line scans: lines at
// and below a have no LOS state, the line just above b has one. The LOS arc opens from zero
// width at ω_cr, so the line above is taken kAbove higher, where it is wide enough (> 0.05 rad)
// for the δ scan to land in it.
void expect_strict_omega_cr_matches_line_scans(const GflModel& model, double lo, double hi) {
  const OmegaCrResult cr = scan(model);
  ASSERT_TRUE(cr.strict && cr.strict_bracket[0] && cr.strict_bracket[1]);
  EXPECT_GT(*cr.strict, lo);
  EXPECT_LT(*cr.strict, hi);
  const double a = *cr.strict_bracket[0], b = *cr.strict_bracket[1];
  EXPECT_LE(b - a, 1e-3 + 1e-12);
  constexpr int kStates = 720;     // per period: 8.7 mrad apart
  constexpr double kAbove = 0.05;  // rad/s above the bracket
  for (double w : {a - 0.005, a - 0.5, 0.0, -10.0, -30.0})
    EXPECT_EQ(los_on_line(model, w, kStates), 0) << "LOS found below the bracket, omega = " << w;
  EXPECT_GT(los_on_line(model, b + kAbove, kStates), 0) << "no LOS just above the bracket";
}

TEST(OmegaCrTruth, StrictBracketAtKi50MatchesLineScans) {
  // Issue 9: direct line scans put the true strict ω_cr at K_i = 50 around 2–2.5 rad/s.
  expect_strict_omega_cr_matches_line_scans(table_vi_with(&Params::Ki, 50.0), 2.0, 2.5);
}

TEST(OmegaCrTruth, StrictBracketAtXc024MatchesLineScans) {
  // Issue 9: independent simulation puts it between 4.62 and 4.64 rad/s.
  expect_strict_omega_cr_matches_line_scans(table_vi_with(&Params::Xc, 0.24), 4.62, 4.64);
}

TEST(OmegaCrTruth, LosFractionsAboveOmegaCrMatchLineScans) {
  // Issue 9: the fractions above ω_cr were overstated. The simulated LOS share of evenly spaced
  // states on a line estimates the fraction to within about one spacing per LOS arc.
  constexpr int kStates = 720;
  constexpr double kShareTolerance = 2.0 / kStates;  // one state at each end of the LOS arc
  for (const auto& [member, value, omega] :
       {std::make_tuple(&Params::Ki, 50.0, 10.0), std::make_tuple(&Params::Xc, 0.24, 10.0),
        std::make_tuple(&Params::Xc, 0.6, -20.0)}) {
    const GflModel model = table_vi_with(member, value);
    const LineLos line = line_los(trm(gfl_scenario(model)), omega);
    const double simulated = static_cast<double>(los_on_line(model, omega, kStates)) / kStates;
    EXPECT_NEAR(line.fraction, simulated, kShareTolerance) << value << ", omega = " << omega;
    EXPECT_GT(simulated, 0.0);
  }
}

TEST(OmegaCrTruth, ResultsDoNotDependOnTheTraceBox) {
  // Issue 9: closing the curves along the trace box made A depend on it. Twice the margins
  // trace the branches further; ω_cr, the LOS fractions and the area must not move.
  const GflModel model = table_vi_with(&Params::Ki, 50.0);
  TrmOptions wide;
  wide.trace_margin_delta *= 2;
  wide.trace_margin_omega *= 2;
  const StabilityDomain a = trm(gfl_scenario(model)), b = trm(gfl_scenario(model), wide);
  const OmegaCrResult ra = omega_cr(a), rb = omega_cr(b);
  ASSERT_TRUE(ra.strict && rb.strict);
  EXPECT_NEAR(*ra.strict, *rb.strict, 1e-3);  // the bisection's tolerance
  ASSERT_EQ(ra.lines.size(), rb.lines.size());
  constexpr double kTracingTolerance = 1e-6;  // LOS share; crossings agree to ~1e-8 rad
  for (size_t k = 0; k < ra.lines.size(); ++k)
    EXPECT_NEAR(ra.lines[k].fraction, rb.lines[k].fraction, kTracingTolerance) << ra.lines[k].omega;
  EXPECT_NEAR(a.area(), b.area(), 1e-6 * a.area());
}

}  // namespace
}  // namespace lyapkit
