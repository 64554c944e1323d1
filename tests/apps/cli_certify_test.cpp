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
  EXPECT_GT(j["failing_count"].get<long>(), 0);
  ASSERT_FALSE(j["failing"].empty());
  EXPECT_TRUE(j["failing"][0].contains("centre"));
  EXPECT_TRUE(j["failing"][0].contains("width"));
  const RunResult r = run_lyapkit(args + " --require-certified");
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("not certified"), std::string::npos) << r.err;
}

TEST(CliCertify, BadInputIsOneLineAndNonZero) {
  for (const std::string args :
       {"certify --level 0", "certify --level -1", "certify --degree 50", "certify --method sos",
        "certify --set Ic=5", "certify --phi 1,0"}) {
    const RunResult r = run_lyapkit(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
  }
}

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

// A 3-state model without --degree certifies V^(6) (certify_n.h: default_certify_degree), here at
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
        "certify --model smib --rf 2", "certify --model smib --phi 1,0",
        "certify --model smib --level 0", "certify --model nosuch"}) {
    const RunResult r = run_lyapkit(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
  }
  const RunResult four = run_lyapkit("certify --model smib_one_axis");
  EXPECT_NE(four.err.find("4 states"), std::string::npos) << four.err;
}

}  // namespace
}  // namespace lyapkit::test
