// CctOptions validate themselves: real_cct never runs with options that cannot end
// (tolerance 0, scan step 0) or that exceed its work budget.
#include <gtest/gtest.h>

#include <cmath>

#include "solvers/cct.h"
#include "tests/expect_error.h"

namespace lyapkit {
namespace {

using test::expect_error;

TEST(CctOptions, RealCctRefusesOptionsThatCannotEnd) {
  const GflModel model{Params{}};
  CctOptions zero_tolerance;
  zero_tolerance.tolerance = 0;
  expect_error([&] { real_cct(model, zero_tolerance); },
               "cct: tolerance must be in [1e-09, 0.1] s, got 0");
  CctOptions zero_step;
  zero_step.scan_step = 0;
  expect_error([&] { real_cct(model, zero_step); },
               "cct: scan_step must be in [t_max/5000 = 0.0004, t_max = 2] s");
  CctOptions huge_tolerance;
  huge_tolerance.tolerance = 1e300;
  expect_error([&] { real_cct(model, huge_tolerance); }, "cct: tolerance must be in");
  CctOptions long_search;
  long_search.t_max = 1e9;
  expect_error([&] { real_cct(model, long_search); }, "cct: t_max must be in (0, 100] s");
  CctOptions nan_step;
  nan_step.scan_step = std::nan("");
  expect_error([&] { real_cct(model, nan_step); }, "cct: scan_step must be in");
}

TEST(CctOptions, TheDefaultsAndTheBudgetEdgeAreAccepted) {
  EXPECT_NO_THROW(CctOptions{}.validate());
  CctOptions edge;
  edge.scan_step = edge.t_max / kMaxCctScanSteps;
  EXPECT_NO_THROW(edge.validate());
}

}  // namespace
}  // namespace lyapkit
