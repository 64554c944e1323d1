// φ tuning (SPEC §4): starting from the poor φ = (1, 0, 1), the search finds a φ whose
// verified region is much larger and whose estimate is conservative and closer to the real CCT.
#include "solvers/methods/phi_tuning.h"

#include <gtest/gtest.h>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/flow/ecct.h"
#include "symbolic/dynamics.h"
#include "tests/flow_fixtures.h"

namespace lyapkit {
namespace {

TEST(PhiTuning, ImprovesOnAPoorPhiAndStaysConservative) {
  const GflModel model{Params{}};
  const TaylorSystem system = taylor_gfl(model.stage(Stage::kPostFault), model.sep_delta(), {15});
  const VectorField f = post_fault_field(gfl_scenario(model));
  PhiTuningOptions options;
  const PhiTuningResult start = [&] {
    PhiTuningOptions one = options;
    one.max_evaluations = 4;  // BOBYQA's minimum: the start and its first probes
    return tune_phi(system, f, {1.0, 0.0, 1.0}, one);
  }();
  const PhiTuningResult tuned = tune_phi(system, f, {1.0, 0.0, 1.0}, options);
  ASSERT_GT(tuned.area, 0.0);
  EXPECT_GT(tuned.area, 1.2 * start.area);
  EXPECT_GT(4 * tuned.q[2], tuned.q[1] * tuned.q[1]);  // positive definite

  // The winner, rebuilt exactly and re-verified with the full level search.
  ZubovOptions zo;
  zo.q = {tuned.q.begin(), tuned.q.end()};
  const Polynomial2 V = dense2(zubov(system, zo).V, "test");
  const CriticalLevelResult level = critical_level(graded(V), f);
  ASSERT_TRUE(level.verified);
  const EcctResult e = ecct(gfl_scenario(model), test::level_region(V, *level.c));
  ASSERT_TRUE(e.ecct && e.cct);
  EXPECT_TRUE(e.conservative);
  EXPECT_LT(*e.error, 0.05);
}

TEST(PhiTuning, RejectsAnIndefiniteStart) {
  const GflModel model{Params{}};
  const TaylorSystem system = taylor_gfl(model.stage(Stage::kPostFault), model.sep_delta(), {15});
  EXPECT_THROW(tune_phi(system, post_fault_field(gfl_scenario(model)), {1.0, 3.0, 1.0}, {}), Error);
}

}  // namespace
}  // namespace lyapkit
