// The `zubov` and `ablm` commands (SPEC §7), run as separate processes: JSON contract keys,
// Table III / Table II behaviour at R_f = 1 ohm, the ABLM not-conservative label, bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "tests/apps/cli_runner.h"

namespace {

using namespace lyapkit::test;
using nlohmann::json;

// SPEC §4: with q = (1, 0, 0.05) at M = 16 estimates within 1% of the real CCT are reachable.
constexpr double kZubovErrorBound = 0.01;

TEST(CliZubov, JsonHasTheContractKeysAndAConservativeEstimate) {
  const json j = run_json("zubov --degree 16 --phi 1,0,0.05 --rf 1 --json");
  for (const char* key :
       {"degree", "c", "ecct", "cct", "error", "conservative", "coefficients", "seconds"})
    EXPECT_TRUE(j.contains(key)) << "missing key " << key;
  EXPECT_EQ(j["degree"], 16);
  EXPECT_GT(j["c"].get<double>(), 0.0);
  // The figures are the certified level's; the sampled (ray) level stands beside them, above it
  // but by at most 2 % (the proof starts at 0.99 of it and searches up).
  EXPECT_EQ(j["decision"], "certified");
  EXPECT_TRUE(j["certified"].get<bool>()) << j["certificate_message"];
  ASSERT_TRUE(j["certify"].is_object());
  EXPECT_EQ(j["c"].get<double>(), j["certify"]["c_certified"].get<double>());
  const double sampled = j["sampled"]["c"].get<double>();
  EXPECT_LE(j["c"].get<double>(), sampled);
  EXPECT_GE(j["c"].get<double>(), 0.98 * sampled);
  EXPECT_TRUE(j["sampled"]["check_passed"].get<bool>());
  EXPECT_TRUE(j["conservative"].get<bool>());
  EXPECT_LE(j["ecct"].get<double>(), j["cct"].get<double>());
  EXPECT_GE(j["error"].get<double>(), 0.0);
  EXPECT_LT(j["error"].get<double>(), kZubovErrorBound);
  ASSERT_TRUE(j["coefficients"].is_array());
  EXPECT_FALSE(j["coefficients"].empty());
  for (const auto& t : j["coefficients"]) {
    ASSERT_EQ(t.size(), 3u);
    const int i = t[0], k = t[1];
    EXPECT_GE(i + k, 2);
    EXPECT_LE(i + k, 16);
  }
}

TEST(CliZubov, DegreeSweepPrintsOneRowPerDegree) {
  const json j = run_json("zubov --degrees 4:8:2 --double --rf 1 --json");
  ASSERT_TRUE(j["rows"].is_array());
  ASSERT_EQ(j["rows"].size(), 3u);
  EXPECT_EQ(j["rows"][0]["degree"], 4);
  EXPECT_EQ(j["rows"][2]["degree"], 8);
}

// --uncertified, for the built-in GFL and the model files alike: no proof, so no certified
// figure and nothing called conservative (null without a [fault] stage); the sampled figures
// alone, labelled.
struct UncertifiedRun {
  const char* name;
  const char* args;
  bool fault;  // the model has a [fault] stage (a real CCT)
};

class CliZubovUncertified : public ::testing::TestWithParam<UncertifiedRun> {};

TEST_P(CliZubovUncertified, GivesOnlyTheSampledFigures) {
  const json j = run_json(std::string("zubov ") + GetParam().args + " --uncertified --json");
  EXPECT_EQ(j["decision"], "sampled");
  EXPECT_FALSE(j["certified"].get<bool>());
  EXPECT_TRUE(j["c"].is_null());
  EXPECT_TRUE(j["ecct"].is_null());
  if (GetParam().fault)
    EXPECT_FALSE(j["conservative"].get<bool>());
  else
    EXPECT_TRUE(j["conservative"].is_null());
  EXPECT_TRUE(j["certify"].is_null());
  EXPECT_GT(j["sampled"]["c"].get<double>(), 0.0);
  EXPECT_NE(j["sampled"]["note"].get<std::string>().find("not proved"), std::string::npos);
  if (!GetParam().fault) return;
  // eCCT below the real CCT, both from the scenario API.
  ASSERT_TRUE(j["sampled"]["ecct"].is_number()) << j["sampled"]["ecct_message"];
  ASSERT_TRUE(j["cct"].is_number()) << j["sampled"]["ecct_message"];
  EXPECT_GT(j["sampled"]["ecct"].get<double>(), 0.0);
  EXPECT_LE(j["sampled"]["ecct"].get<double>(), j["cct"].get<double>());
}

// The four models of the toolkit's suites (M = 10 for the 3-state filter model: README).
INSTANTIATE_TEST_SUITE_P(
    Models, CliZubovUncertified,
    ::testing::Values(UncertifiedRun{"gfl", "--degree 8 --double", true},
                      UncertifiedRun{"smib", "--model smib --degree 8", true},
                      UncertifiedRun{"vanderpol", "--model vanderpol --degree 8", false},
                      UncertifiedRun{"gfl_pll_lpf", "--model gfl_pll_lpf --degree 10", true}),
    [](const ::testing::TestParamInfo<UncertifiedRun>& info) { return info.param.name; });

TEST(CliAblm, JsonSaysNotConservativeWithAWarning) {
  for (const char* approx : {"ray", "trapezoid"}) {
    const json j = run_json(std::string("ablm --approx ") + approx + " --rf 1 --json");
    for (const char* key : {"c", "ecct", "cct", "error", "conservative", "seconds", "warning"})
      EXPECT_TRUE(j.contains(key)) << approx << ": missing key " << key;
    EXPECT_FALSE(j["conservative"].get<bool>()) << approx;
    EXPECT_NE(j["warning"].get<std::string>().find("not conservative"), std::string::npos);
    EXPECT_LT(j["error"].get<double>(), 0.0) << approx;  // radical: estimate above the real CCT
  }
}

TEST(CliZubov, TunePhiTurnsAPoorPhiIntoAGoodConservativeOne) {
  // SPEC §4: with q = (1, 0, 1) the estimate is poor; the tuned φ must do clearly better.
  const json poor = run_json("zubov --degree 16 --phi 1,0,1 --double --rf 1 --json");
  const json tuned = run_json("zubov --degree 16 --phi 1,0,1 --double --tune-phi --rf 1 --json");
  ASSERT_TRUE(tuned["tuned_phi"].is_object());
  EXPECT_TRUE(tuned["conservative"].get<bool>());
  EXPECT_LT(tuned["error"].get<double>(), poor["error"].get<double>());
  // The tuning maximises the sampled region: its sampled estimate reaches SPEC §4's 1 % (the
  // certified level lies a little below the sampled one, so its estimate a little lower).
  EXPECT_LT(tuned["sampled"]["error"].get<double>(), kZubovErrorBound);
  EXPECT_GT(tuned["area"].get<double>(), poor["area"].get<double>());
  EXPECT_GT(tuned["coverage"].get<double>(), 0.0);
  EXPECT_LT(tuned["coverage"].get<double>(), 1.0);  // inside the exact domain, never all of it
}

TEST(CliZubov, HigherPhiTermsChangeTheFunctionAndStayConservative) {
  const json plain = run_json("zubov --degree 16 --double --rf 1 --json");
  const json more =
      run_json("zubov --degree 16 --double --phi-terms '4,0,0.1;0,4,0.0001' --rf 1 --json");
  EXPECT_EQ(more["phi_terms"], "4,0,0.1;0,4,0.0001");
  EXPECT_NE(more["c"].get<double>(), plain["c"].get<double>());
  EXPECT_TRUE(more["conservative"].get<bool>());
}

TEST(CliAblm, EnergyFunctionShowsItsNegativeDampingViolation) {
  const json j = run_json("ablm --approx none --rf 1 --json");
  EXPECT_FALSE(j["conservative"].get<bool>());
  ASSERT_TRUE(j["lyapunov_violation"].is_object());
  EXPECT_GT(j["lyapunov_violation"]["vdot"].get<double>(), 0.0);
  EXPECT_LT(j["lyapunov_violation"]["value"].get<double>(), j["c"].get<double>());
}

TEST(CliZubov, BadInputExitsNonZeroNamingIt) {
  const std::pair<const char*, const char*> cases[] = {
      {"zubov --degree 50", "zubov: degree must be 2..40"},
      {"zubov --phi 1,0", "--phi"},
      {"zubov --phi 1,3,1", "phi"},
      {"zubov --phi-terms 4,0", "--phi-terms"},
      {"zubov --phi-terms 1,0,2", "phi term"},
      {"zubov --tune-phi --phi-terms 4,0,0.1", "--phi-terms"},
      {"zubov --form x", "--form"},
      {"zubov --rf -1", "--rf"},
      {"zubov --degrees 8:4", "degrees A:B:S"},
      {"ablm --approx foo", "--approx"},
      {"ablm --rf 0", "--rf"},
  };
  for (const auto& [args, name] : cases) {
    const RunResult r = run_lyapkit(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_NE(r.err.find(name), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
  }
}

}  // namespace
