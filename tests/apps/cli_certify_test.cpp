// `lyapkit certify` (issue 11): the acceptance command's JSON, the exit codes of an uncertified
// result (0, or 3 with --require-certified) and one-line errors for bad input.
#include <gtest/gtest.h>

#include "tests/apps/cli_runner.h"

namespace lyapkit::test {
namespace {

// Issue 11 acceptance: c_certified ≥ 98% of the verified (ray) level.
constexpr double kAcceptedShare = 0.98;

TEST(CliCertify, AcceptanceZubovDegree16) {
  const nlohmann::json j = run_json("certify --method zubov --degree 16 --phi 1,0,0.05 --json");
  EXPECT_TRUE(j["certified"].get<bool>());
  ASSERT_TRUE(j["c_certified"].is_number());
  EXPECT_GE(j["c_certified"].get<double>(), kAcceptedShare * j["c_verified"].get<double>());
  EXPECT_GT(j["boxes"].get<long>(), 0);
  EXPECT_GT(j["seconds"].get<double>(), 0);
  EXPECT_EQ(j["failing_count"].get<long>(), 0);
  // eCCT at the certified level is conservative against the real CCT.
  EXPECT_LE(j["ecct"].get<double>(), j["cct"].get<double>());
  EXPECT_TRUE(j["conservative"].get<bool>());
}

TEST(CliCertify, UncertifiedIsAnAnalysisResultUnlessRequired) {
  // Above its verified level 0.445 the region of V^(4), φ = (1, 0, 1), holds a V̇ = 0 point.
  const std::string args =
      "certify --method zubov --degree 4 --phi 1,0,1 --level 0.6 --no-search --json";
  const nlohmann::json j = run_json(args);
  EXPECT_FALSE(j["certified"].get<bool>());
  EXPECT_EQ(j["decision"], "not decided");  // no bounded B: no counterexample either
  EXPECT_TRUE(j["c_refuted"].is_null());
  EXPECT_EQ(j["c_not_decided"].get<double>(), 0.6);
  EXPECT_GT(j["failing_count"].get<long>(), 0);
  ASSERT_FALSE(j["failing"].empty());
  EXPECT_TRUE(j["failing"][0].contains("centre"));
  EXPECT_TRUE(j["failing"][0].contains("width"));
  EXPECT_TRUE(j["failing"][0].contains("why"));
  const RunResult r = run_lyapkit(args + " --require-certified");
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("not certified"), std::string::npos) << r.err;
}

// Issue 21: K_p = 5's ATRM expansion certifies (it was "c_refuted: 0.0015", boxes next to the SEP
// that the prover could not decide). c_refuted comes only with its counterexample, and a failing
// level without one is c_not_decided, with why.
TEST(CliCertify, AtrmAtKp5IsCertified) {
  const nlohmann::json j = run_json("certify --method atrm --set Kp=5 --json");
  EXPECT_TRUE(j["certified"].get<bool>()) << j["proof_message"];
  EXPECT_EQ(j["decision"], "certified");
  EXPECT_EQ(j["failing_count"].get<long>(), 0);
  ASSERT_TRUE(j["c_certified"].is_number());
  EXPECT_GE(j["c_certified"].get<double>(), kAcceptedShare * j["c_sampled"].get<double>());
  EXPECT_EQ(j["c_sampled"], j["c_verified"]);
  EXPECT_EQ(j["c_refuted"].is_null(), j["counterexample"].is_null());
  EXPECT_EQ(j["c_not_decided"].is_null(), j["not_decided"].is_null());
  if (j["counterexample"].is_object()) {
    EXPECT_LE(j["counterexample"]["v"][1].get<double>(), j["c_refuted"].get<double>());
    EXPECT_GE(j["counterexample"]["vdot"][0].get<double>(), 0);
  }
}

// Above V^(16)'s sampled level 0.8546 a point of the region has V̇ > 0: "refuted", with it, in the
// JSON and in the text.
TEST(CliCertify, RefutedNamesItsCounterexample) {
  const std::string args = "certify --method zubov --degree 16 --level 0.86 --no-search";
  const nlohmann::json j = run_json(args + " --json");
  EXPECT_FALSE(j["certified"].get<bool>());
  EXPECT_EQ(j["decision"], "refuted");
  EXPECT_EQ(j["c_refuted"].get<double>(), 0.86);
  EXPECT_TRUE(j["c_not_decided"].is_null());
  const nlohmann::json& x = j["counterexample"];
  ASSERT_TRUE(x.is_object());
  EXPECT_EQ(x["point"].size(), 2u);
  EXPECT_LE(x["v"][1].get<double>(), 0.86);
  EXPECT_GT(x["vdot"][0].get<double>(), 0);
  const RunResult text = run_lyapkit(args);
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("decision      refuted"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("c_refuted     0.860000  (counterexample x = ("), std::string::npos)
      << text.out;
  EXPECT_EQ(text.out.find("verified"), std::string::npos) << text.out;
}

// Bad input: one stderr line, nothing on stdout, a non-zero exit; for the built-in GFL and the
// model files alike, then what only one of them refuses.
void expect_refused(const std::string& args) {
  const RunResult r = run_lyapkit(args);
  EXPECT_NE(r.status, 0) << args;
  EXPECT_EQ(r.out, "") << args;
  EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
}

class CliCertifyModels : public ::testing::TestWithParam<std::string> {};

TEST_P(CliCertifyModels, BadInputIsOneLineAndNonZero) {
  for (const std::string bad :
       {"--level 0", "--level -1", "--degree 50", "--method sos", "--phi 1,0"})
    expect_refused("certify " + GetParam() + bad);
}

INSTANTIATE_TEST_SUITE_P(Models, CliCertifyModels,
                         ::testing::Values("", "--model smib ", "--model vanderpol ",
                                           "--model gfl_pll_lpf "));

TEST(CliCertify, BadInputIsOneLineAndNonZero) { expect_refused("certify --set Ic=5"); }

// `--model`: a model file's certificate with n numbers per box; twice the level fails with the
// failing boxes named, exit 3 under --require-certified.
TEST(CliCertify, ModelFileSmib) {
  const nlohmann::json j = run_json("certify --model smib --no-search --json");
  EXPECT_EQ(j["model"], "smib");
  EXPECT_TRUE(j["certified"].get<bool>()) << j["proof_message"];
  EXPECT_EQ(j["box"].size(), 2u);
  EXPECT_EQ(j["grid"]["n"].size(), 2u);
  EXPECT_EQ(j["local_certificate"]["n"].size(), 2u);
  EXPECT_EQ(j["local_certificate"]["P"].size(), 3u);
  EXPECT_GT(j["boxes"].get<long>(), 0);
  const std::string twice = "certify --model smib --no-search --json --level " +
                            std::to_string(2 * j["level"].get<double>());
  const nlohmann::json f = run_json(twice);
  EXPECT_FALSE(f["certified"].get<bool>());
  ASSERT_FALSE(f["failing"].empty());
  EXPECT_EQ(f["failing"][0]["centre"].size(), 2u);
  const RunResult r = run_lyapkit(twice + " --require-certified");
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
}

// A 3-state model without --degree certifies V^(6) (certify.h: default_certify_degree), here at
// a low level so that the proof is short; --degree overrides it.
TEST(CliCertify, ThreeStateModelDefaultsToDegreeSix) {
  const nlohmann::json j = run_json("certify --model gfl_pll_lpf --no-search --level 0.02 --json");
  EXPECT_EQ(j["degree"].get<int>(), 6);
  EXPECT_TRUE(j["certified"].get<bool>()) << j["proof_message"];
  EXPECT_EQ(j["box"].size(), 3u);
  EXPECT_EQ(j["states"].size(), 3u);
  const nlohmann::json four =
      run_json("certify --model gfl_pll_lpf --degree 4 --no-search --level 0.02 --json");
  EXPECT_EQ(four["degree"].get<int>(), 4);
}

TEST(CliCertify, ModelFileBadInputIsOneLineAndNonZero) {
  for (const std::string args :
       {"certify --model smib_one_axis", "certify --model smib --method atrm",
        "certify --model smib --rf 2", "certify --model nosuch"})
    expect_refused(args);
  const RunResult four = run_lyapkit("certify --model smib_one_axis");
  EXPECT_NE(four.err.find("4 states"), std::string::npos) << four.err;
}

}  // namespace
}  // namespace lyapkit::test
