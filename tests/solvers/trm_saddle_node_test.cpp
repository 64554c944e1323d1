// TRM near a saddle-node (issue 9, part 6): at I_c = 2.2515 (1 − P_m/P_e = 1.6e-5) the domain
// is a blob about 0.02 rad by 0.035 rad/s; its area must match an independent computation, and
// closer still the domain is refused as unresolvable rather than given a wrong area.
#include <gtest/gtest.h>

#include <cmath>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "solvers/domain/trm.h"
#include "tests/flow_fixtures.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

using test::table_vi_with;

// Area of A by simulation alone: on rows ω = const, the δ-interval of states that settle on
// the SEP (found on a coarse δ grid, its ends bisected), integrated over ω by the trapezoid rule.
double simulated_area(const GflModel& model) {
  const double gap = model.uep_delta() - model.sep_delta();
  ClassifyOptions o;
  o.capture_radius = 0.2 * gap;  // inside the tiny basin
  o.t_max = 400;                 // the SEP's decay rate is only 0.03 1/s here
  auto in_a = [&](double d, double w) {
    const Outcome r = test::classify_post_fault(model, {d, w}, o);
    return r.settled && r.sep_index == 0;
  };
  constexpr double kDeltaLo = 1.54, kDeltaHi = 1.66, kCoarse = 2e-3, kFine = 1e-6;  // rad
  constexpr double kOmegaLo = -0.04, kOmegaHi = 0.01, kRow = 1e-3;                  // rad/s
  auto row_length = [&](double w) {
    double first = NAN, last = NAN;
    for (double d = kDeltaLo; d <= kDeltaHi; d += kCoarse)
      if (in_a(d, w)) {
        if (std::isnan(first)) first = d;
        last = d;
      }
    if (std::isnan(first)) return 0.0;
    auto edge = [&](double inside, double outside) {
      while (std::abs(outside - inside) > kFine) {
        const double m = 0.5 * (inside + outside);
        (in_a(m, w) ? inside : outside) = m;
      }
      return inside;
    };
    return edge(last, last + kCoarse) - edge(first, first - kCoarse);
  };
  double area = 0, previous = row_length(kOmegaLo);
  for (double w = kOmegaLo + kRow; w <= kOmegaHi + 1e-12; w += kRow) {
    const double l = row_length(w);
    area += 0.5 * kRow * (previous + l);
    previous = l;
  }
  return area;
}

TEST(TrmSaddleNode, AreaOfTheTinyDomainAgreesWithSimulation) {
  const GflModel model = table_vi_with(&Params::Ic, 2.2515);
  const double area = trm(gfl_scenario(model)).area();
  const double simulated = simulated_area(model);
  // The simulated rows are 1e-3 rad/s apart across a blob 0.035 rad/s tall whose ends are
  // square-root tips: the trapezoid rule is good to a few per cent there.
  constexpr double kRowRuleTolerance = 0.05;
  EXPECT_NEAR(area, simulated, kRowRuleTolerance * simulated);
  EXPECT_GT(simulated, 1e-4);
}

TEST(TrmSaddleNode, TooCloseToResolveIsAnError) {
  const GflModel model = table_vi_with(&Params::Ic, 2.25153712);
  try {
    trm(gfl_scenario(model));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("too close to the saddle-node"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lyapkit
