#include "solvers/atrm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lib/error.h"
#include "lib/model.h"
#include "solvers/cct.h"
#include "solvers/critical_level.h"
#include "tests/table_vi.h"

namespace lyapkit {
namespace {

using test::model_with_rf;

// The paper's unsound one-expansion ATRM is 8–9 % low (Table IV); the sound default must beat
// it while certified.
constexpr double kPaperAtrmError = 0.08;

TEST(Atrm, SoundDefaultIsCertifiedAndConservativeForEveryFaultResistance) {
  for (double rf : {3.0, 1.0, 0.5, 0.1}) {
    const GflModel model = model_with_rf(rf);
    const AtrmResult r = atrm(model);
    const double cct = *real_cct(model).cct;  // independent of atrm's own CCT
    ASSERT_TRUE(r.sound_start);
    ASSERT_TRUE(r.certified) << "R_f " << rf;
    const AtrmExpansion& last = r.expansions.back();
    ASSERT_TRUE(last.ecct);
    EXPECT_TRUE(last.check.verified);
    EXPECT_GE(*last.check.c, r.k0);
    EXPECT_LE(*last.ecct, cct) << "R_f " << rf;
    EXPECT_TRUE(r.conservative);
    EXPECT_LT((cct - *last.ecct) / cct, kPaperAtrmError) << "R_f " << rf;
  }
}

TEST(Atrm, EveryExpansionIsConservativeAndNoWorseThanTheOneBefore) {
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.degrees = {4, 8, 12};
  const AtrmResult r = atrm(model, o);
  const double cct = *real_cct(model).cct;
  ASSERT_EQ(r.expansions.size(), 3u);
  double previous = 0;
  for (const auto& x : r.expansions) {
    EXPECT_TRUE(x.certified) << "N " << x.degree;
    ASSERT_TRUE(x.ecct);
    EXPECT_LE(*x.ecct, cct) << "N " << x.degree;
    EXPECT_TRUE(x.conservative);
    EXPECT_FALSE(x.fell_back) << "N " << x.degree;  // the growth is real, not the guard's
    EXPECT_GE(*x.ecct, previous) << "N " << x.degree;
    EXPECT_GT(x.t_s, x.t_used);
    previous = *x.ecct;
  }
}

TEST(Atrm, TsIsWhereTheLevelCheckFirstFails) {
  // Just past t_s the critical level of V_t is below k0 (or unverified); at t_used it is not.
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.degrees = {6};
  const AtrmResult r = atrm(model, o);
  const AtrmExpansion& x = r.expansions[0];
  ASSERT_TRUE(x.t_s_found);
  EXPECT_LE(x.t_s - x.t_used, o.t_tol);
  EXPECT_GT(x.t_s, 0.0);
  EXPECT_TRUE(x.certified);
}

TEST(Atrm, PaperStartRunsButIsReportedUncertified) {
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.v0 = std::array<double, 3>{1.0, 0.0, 0.01};
  o.k0 = 0.8;
  o.degrees = {4, 8, 12};
  const AtrmResult r = atrm(model, o);
  EXPECT_FALSE(r.sound_start);
  EXPECT_FALSE(r.certified);
  EXPECT_FALSE(r.conservative);
  for (const auto& x : r.expansions) EXPECT_FALSE(x.conservative);
  EXPECT_GT(r.expansions[0].t_s, 0.0);
  EXPECT_NE(r.message.find("not a Lyapunov function"), std::string::npos);
}

TEST(Atrm, PaperStartHasIncreasingVdotOnPartOfItsEllipse) {
  const GflModel model = model_with_rf(1.0);
  Polynomial2 V0(2);
  V0.at(2, 0) = 1.0;
  V0.at(0, 2) = 0.01;
  const auto arcs = positive_vdot_arcs(V0, 0.8, post_fault_field(model));
  ASSERT_FALSE(arcs.empty());
  // The main arc: δ above the SEP, ω > 0 (the side a clearing state leaves through).
  EXPECT_GT(arcs[0].worst[0], 0.0);
  EXPECT_GT(arcs[0].worst[1], 0.0);
  EXPECT_GT(arcs[0].max_vdot, 0.0);
}

TEST(Atrm, RefusesALevelAtOrAboveTheStartFunctionsCriticalLevel) {
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.k0 = 50.0;
  o.degrees = {4};
  try {
    atrm(model, o);
    FAIL() << "k0 above the start's level accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("critical level"), std::string::npos) << e.what();
  }
}

TEST(Atrm, RejectsBadOptions) {
  const GflModel model = model_with_rf(1.0);
  AtrmOptions o;
  o.degrees = {8, 4};
  EXPECT_THROW(atrm(model, o), Error);
  o.degrees = {1};
  EXPECT_THROW(atrm(model, o), Error);
  o.degrees = {4};
  o.v0 = std::array<double, 3>{1.0, 0.0, -1.0};
  o.k0 = 0.8;
  EXPECT_THROW(atrm(model, o), Error);
  o.v0 = std::array<double, 3>{1.0, 0.0, 0.01};
  o.k0.reset();
  EXPECT_THROW(atrm(model, o), Error);
}

}  // namespace
}  // namespace lyapkit
