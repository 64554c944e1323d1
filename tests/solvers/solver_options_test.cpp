// The solvers' options validate themselves: no public entry point runs with options that
// cannot end (tolerance 0, scan step 0), exceed a work budget (2^31 rays, 10^9 trials) or
// overflow (a degree sweep with step 2^31 − 1).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "lib/gfl/gfl_system.h"
#include "lib/gfl/params.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/certify/certify_options.h"
#include "solvers/domain/omega_cr.h"
#include "solvers/domain/reference_domain.h"
#include "solvers/domain/trm.h"
#include "solvers/flow/cct.h"
#include "solvers/gfl/simulation.h"
#include "solvers/level/critical_level.h"
#include "solvers/level/lyapunov_check.h"
#include "solvers/methods/atrm.h"
#include "solvers/methods/phi_tuning.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "solvers/network/load_flow.h"
#include "solvers/network/multi_machine.h"
#include "solvers/network/study.h"
#include "symbolic/dynamics.h"
#include "tests/expect_error.h"
#include "tests/flow_fixtures.h"

namespace lyapkit {
namespace {

using test::expect_error;

// An options struct with one field spoilt, and the error its use must raise.
struct BadOptions {
  std::string message;
  std::function<void(const char* where)> use;
};

// Options of type O from `spoil`, used by `use(options, where)`.
template <class O, class Spoil, class Use>
BadOptions bad(std::string message, Spoil spoil, Use use) {
  O o;
  spoil(o);
  return {std::move(message), [o, use](const char* where) { use(o, where); }};
}

TEST(CctOptions, RealCctRefusesOptionsThatCannotEnd) {
  const GflModel model{Params{}};
  const auto cct = [&](const std::string& message, void (*spoil)(CctOptions&)) {
    return bad<CctOptions>(message, spoil, [&model](const CctOptions& o, const char*) {
      real_cct(gfl_scenario(model), o);
    });
  };
  const std::vector<BadOptions> cases = {
      cct("cct: tolerance must be in [1e-09, 0.1] s, got 0",
          [](CctOptions& o) { o.tolerance = 0; }),
      cct("cct: scan_step must be in [t_max/5000 = 0.0004, t_max = 2] s",
          [](CctOptions& o) { o.scan_step = 0; }),
      cct("cct: tolerance must be in", [](CctOptions& o) { o.tolerance = 1e300; }),
      cct("cct: t_max must be in (0, 100] s", [](CctOptions& o) { o.t_max = 1e9; }),
      cct("cct: scan_step must be in", [](CctOptions& o) { o.scan_step = std::nan(""); }),
  };
  for (const BadOptions& c : cases) expect_error([&] { c.use("cct"); }, c.message);
}

TEST(CctOptions, TheDefaultsAndTheBudgetEdgeAreAccepted) {
  EXPECT_NO_THROW(CctOptions{}.validate("cct"));
  CctOptions edge;
  edge.scan_step = edge.t_max / kMaxCctScanSteps;
  EXPECT_NO_THROW(edge.validate("cct"));
}

// One signature: every options struct's validate(where) names the caller's `where` and the field.
TEST(OptionsValidate, EveryStructNamesWhereAndTheField) {
  const auto validate = [](const auto& options, const char* where) { options.validate(where); };
  const std::vector<BadOptions> cases = {
      bad<Params>(
          "here: Ki", [](Params& o) { o.Ki = -1; }, validate),
      bad<CertifyOptions>(
          "here: max_depth", [](CertifyOptions& o) { o.max_depth = 3; }, validate),
      bad<CertifyOptions>(
          "here: ecct: t_max", [](CertifyOptions& o) { o.ecct.t_max = -1; }, validate),
      bad<AtrmOptions>(
          "here: margin", [](AtrmOptions& o) { o.margin = 2; }, validate),
      bad<AtrmOptions>(
          "here: k0", [](AtrmOptions& o) { o.k0 = -1; }, validate),
      bad<CriticalLevelOptions>(
          "here: radius",
          [](CriticalLevelOptions& o) {
            o = CriticalLevelOptions::metric_rays();
            o.radius = 0;
          },
          validate),
      bad<LyapunovCheckOptions>(
          "here: samples", [](LyapunovCheckOptions& o) { o.samples = 4; }, validate),
      bad<LoadFlowOptions>(
          "here: tolerance", [](LoadFlowOptions& o) { o.tolerance = 0; }, validate),
      bad<MultiMachineOptions>(
          "here: dt", [](MultiMachineOptions& o) { o.dt = 0; }, validate),
      bad<StudyOptions>(
          "here: converter.kp", [](StudyOptions& o) { o.converter.kp = 0; }, validate),
      bad<OmegaCrOptions>(
          "here: step", [](OmegaCrOptions& o) { o.step = 0; }, validate),
      bad<PhiTuningOptions>(
          "here: degree", [](PhiTuningOptions& o) { o.degree = 1; }, validate),
      bad<DomainSampleOptions>(
          "here: count", [](DomainSampleOptions& o) { o.count = 0; }, validate),
      bad<SimulationOptions>(
          "here: dt", [](SimulationOptions& o) { o.dt = 0; }, validate),
      bad<TrmOptions>(
          "here: epsilon", [](TrmOptions& o) { o.epsilon = 0; }, validate),
      bad<ZubovLyapunovOptions>(
          "here: degree", [](ZubovLyapunovOptions& o) { o.degree = 1; }, validate),
      bad<ZubovLyapunovOptions>(
          "here: rays",
          [](ZubovLyapunovOptions& o) {
            o.level = CriticalLevelOptions{};
            o.level->rays = 7;
          },
          validate),
  };
  for (const BadOptions& c : cases) expect_error([&] { c.use("here"); }, c.message);
}

// The checks that need the box: ω_cr's scan lines over [omega_lo, omega_hi].
TEST(OmegaCrOptions, TheScanLinesAreCheckedAgainstTheBox) {
  OmegaCrOptions omega;
  omega.step = 1e-3;
  EXPECT_NO_THROW(omega.validate("here"));
  expect_error([&] { omega.check_scan_lines("here", -1e6, 1e6); }, "here: step 0.001 rad/s gives");
  EXPECT_NO_THROW(omega.check_scan_lines("here", -1, 1));
}

TEST(ZubovLyapunovOptions, RefuseRayCountsOutsideTheirRangeBeforeAnyWork) {
  const GflModel model{Params{}};
  for (int rays : {0, 7, kMaxLevelRays + 1, 2147483647}) {
    ZubovLyapunovOptions o;
    o.level = CriticalLevelOptions{};
    o.level->rays = rays;
    expect_error([&] { build_zubov_lyapunov(gfl_scenario(model), o, "zubov"); },
                 "zubov: rays must be 8..100000, got " + std::to_string(rays));
  }
  CriticalLevelOptions lo;
  lo.verify_rays = 2147483647;
  const Polynomial2 V(2);
  expect_error([&] { sublevel_area(graded(V), 1.0, lo); }, "verify_rays must be 8..100000");
}

TEST(ZubovDegreeSweep, StepsFromFirstToLastWithoutOverflow) {
  EXPECT_EQ(zubov_degree_sweep(4, 8, 1, "zubov"), (std::vector<int>{4, 5, 6, 7, 8}));
  EXPECT_EQ(zubov_degree_sweep(4, 20, 4, "zubov"), (std::vector<int>{4, 8, 12, 16, 20}));
  EXPECT_EQ(zubov_degree_sweep(4, 9, 4, "zubov"), (std::vector<int>{4, 8}));
  EXPECT_EQ(zubov_degree_sweep(4, 4, 1, "zubov"), (std::vector<int>{4}));
  EXPECT_EQ(zubov_degree_sweep(2, 40, 2147483647, "zubov"), (std::vector<int>{2}));
  expect_error([] { zubov_degree_sweep(8, 4, 1, "zubov"); }, "zubov: degrees A:B:S must have");
  expect_error([] { zubov_degree_sweep(4, 8, 0, "zubov"); }, "S >= 1, got 4:8:0");
  expect_error([] { zubov_degree_sweep(1, 8, 1, "zubov"); }, "2 <= A <= B <= 40");
  expect_error([] { zubov_degree_sweep(4, 41, 1, "zubov"); }, "2 <= A <= B <= 40");
}

TEST(PhiTuningOptions, RefuseABudgetOrDegreeOutOfRange) {
  const GflModel model{Params{}};
  const StageModel& post = model.stage(Stage::kPostFault);
  const TaylorSystem system = taylor_gfl(post, model.sep_delta(), {3});
  PhiTuningOptions many;
  many.max_evaluations = 1000000000;
  expect_error(
      [&] {
        tune_phi(system, post_fault_field(gfl_scenario(model)), {1, 0, 0.05}, many);
      },
      "tune-phi: max_evaluations must be 4..1000, got 1000000000");
  PhiTuningOptions high;
  high.degree = 41;
  expect_error(
      [&] {
        tune_phi(system, post_fault_field(gfl_scenario(model)), {1, 0, 0.05}, high);
      },
      "tune-phi: degree must be 2..40, got 41");
}

TEST(PhiPositiveDefinite, HoldsWithoutOverflowForHugeFiniteCoefficients) {
  EXPECT_TRUE(phi_positive_definite({1, 0, 0.05}, 2));
  EXPECT_TRUE(phi_positive_definite({1e308, 0, 1e308}, 2));        // 4 q0 q2 would be inf
  EXPECT_FALSE(phi_positive_definite({1e308, 1e308, 1e-308}, 2));  // q1² ≫ 4 q0 q2
  EXPECT_FALSE(phi_positive_definite({1, 2, 1}, 2));               // semidefinite
  EXPECT_FALSE(phi_positive_definite({1, 0, HUGE_VAL}, 2));
  EXPECT_FALSE(phi_positive_definite({1, std::nan(""), 1}, 2));
  EXPECT_FALSE(phi_positive_definite({-1, 0, -1}, 2));
  // n states: n(n+1)/2 graded coefficients.
  EXPECT_TRUE(phi_positive_definite(default_phi(3), 3));
  EXPECT_FALSE(phi_positive_definite({1, 0, 0.05}, 3));            // the wrong size
  EXPECT_FALSE(phi_positive_definite({1, 0, 0, 1, 0, -1e-3}, 3));  // x3² weight negative
}

}  // namespace
}  // namespace lyapkit
