// The `atrm` command (SPEC §7), run as a separate process: JSON contract keys, the sound
// default certified (by the interval prover) and conservative, the paper's start refuted, bad k0
// refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/apps/cli_runner.h"

namespace {

using namespace lyapkit::test;
using nlohmann::json;

TEST(CliAtrm, JsonHasTheContractKeysAndIsCertified) {
  const RunResult r = run_lyapkit("atrm --rf 1 --degrees 4,8,12 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"t_s", "level", "ecct", "cct", "error", "certified", "conservative",
                          "coefficients", "seconds", "sampled", "decision", "certify"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["t_s"].size(), 3u);
  EXPECT_TRUE(j["sampled"].get<bool>());
  // certified: the interval proof of {V <= level}, the certificate's (as `certify --level`).
  EXPECT_TRUE(j["certified"].get<bool>()) << j["certify"]["proof_message"];
  EXPECT_EQ(j["decision"], "certified");
  EXPECT_EQ(j["certify"]["level"].get<double>(), j["level"].get<double>());
  EXPECT_TRUE(j["certify"]["certified"].get<bool>());
  EXPECT_TRUE(j["conservative"].get<bool>());
  EXPECT_LE(j["ecct"].get<double>(), j["cct"].get<double>());
  EXPECT_FALSE(j["coefficients"].empty());
  EXPECT_EQ(j["coefficients"][0].size(), 3u);
}

TEST(CliAtrm, PaperStartIsRefutedAndNotConservative) {
  const RunResult r = run_lyapkit("atrm --v0 1,0,0.01 --k0 0.8 --degrees 4,8 --rf 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j["sampled"].get<bool>());
  EXPECT_FALSE(j["certified"].get<bool>());
  EXPECT_FALSE(j["conservative"].get<bool>());
  EXPECT_EQ(j["decision"], "refuted");
  const json& x = j["certify"]["counterexample"];
  ASSERT_TRUE(x.is_object());
  EXPECT_LE(x["v"][1].get<double>(), 0.8);
  EXPECT_GT(x["vdot"][0].get<double>(), 0);
}

// Issue 21: K_p = 5 said certified from the sampled check while the prover left boxes next to
// the SEP undecided; now `certified` is the prover's, and it proves the region.
TEST(CliAtrm, Kp5IsCertifiedByTheProver) {
  const json j = run_json("atrm --set Kp=5 --json");
  EXPECT_TRUE(j["sampled"].get<bool>());
  EXPECT_EQ(j["certify"]["level"].get<double>(), j["level"].get<double>());
  EXPECT_EQ(j["decision"], j["certify"]["decision"]);
  EXPECT_EQ(j["decision"], "certified") << j["certify"]["proof_message"];
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_EQ(j["certify"]["failing_count"].get<long>(), 0);
  EXPECT_TRUE(j["conservative"].get<bool>());
  EXPECT_LE(j["ecct"].get<double>(), j["cct"].get<double>());
  const RunResult text = run_lyapkit("atrm --set Kp=5");
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("decision      certified"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("verified"), std::string::npos) << text.out;
}

TEST(CliAtrm, ReportsTheBestSampledExpansionAtKp20) {
  // The case: at K_p = 20 the expansions 14, 18, 22 cannot grow past the degree-10
  // one, which passes its sampled check; the result must be it (or a better one), not the last,
  // and the prover certifies it.
  const RunResult r = run_lyapkit("atrm --set Kp=20 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["sampled"].get<bool>());
  EXPECT_TRUE(j["certified"].get<bool>()) << j["certify"]["proof_message"];
  EXPECT_TRUE(j["conservative"].get<bool>());
  EXPECT_EQ(j["reported"], "best sampled expansion");
  EXPECT_GE(j["degree"].get<int>(), 10);
  // Independently: the degree-10 expansion alone passes; the result is at least as good.
  const RunResult ten = run_lyapkit("atrm --set Kp=20 --degrees 6,10 --json");
  ASSERT_EQ(ten.status, 0) << ten.err;
  const json t = json::parse(ten.out);
  ASSERT_TRUE(t["sampled"].get<bool>());
  EXPECT_GE(j["ecct"].get<double>(), t["ecct"].get<double>());
  EXPECT_LE(j["ecct"].get<double>(), j["cct"].get<double>());
  // Every expansion with its status, and why t_s stopped it.
  ASSERT_EQ(j["expansions"].size(), 5u);
  for (const auto& x : j["expansions"]) {
    EXPECT_TRUE(x.contains("status")) << x;
    EXPECT_NE(x["t_s_reason"].get<std::string>().find("level check failed"), std::string::npos)
        << x;
    if (!x["sampled"].get<bool>()) {
      EXPECT_NE(x["reason"].get<std::string>().find("level check failed"), std::string::npos);
    }
  }
  // The coefficients are the reported expansion's.
  int top = 0;
  for (const auto& c : j["coefficients"]) top = std::max(top, c[0].get<int>() + c[1].get<int>());
  EXPECT_LE(top, j["degree"].get<int>());
}

TEST(CliAtrm, PaperStartNamesBothArcsWhereItsVdotIsPositive) {
  const RunResult r = run_lyapkit("atrm --v0 1,0,0.01 --k0 0.8 --degrees 4 --rf 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json arcs = json::parse(r.out)["start_vdot_positive_arcs"];
  ASSERT_EQ(arcs.size(), 2u);
  for (const auto& a : arcs) {
    EXPECT_EQ(a["from"].size(), 2u);
    EXPECT_EQ(a["to"].size(), 2u);
    EXPECT_GT(a["max_vdot"].get<double>(), 0.0);
  }
}

TEST(CliAtrm, RefusesK0AtOrAboveTheStartLevelInOneLine) {
  const RunResult r = run_lyapkit("atrm --k0 100 --degrees 4");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("k0"), std::string::npos) << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
}

}  // namespace
