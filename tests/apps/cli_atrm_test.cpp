// The `atrm` command (SPEC §7), run as a separate process: JSON contract keys, the sound
// default certified and conservative, the paper's start uncertified, bad k0 refused.
#include <gtest/gtest.h>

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
                          "coefficients", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["t_s"].size(), 3u);
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_TRUE(j["conservative"].get<bool>());
  EXPECT_LE(j["ecct"].get<double>(), j["cct"].get<double>());
  EXPECT_FALSE(j["coefficients"].empty());
  EXPECT_EQ(j["coefficients"][0].size(), 3u);
}

TEST(CliAtrm, PaperStartIsUncertifiedAndNotConservative) {
  const RunResult r = run_lyapkit("atrm --v0 1,0,0.01 --k0 0.8 --degrees 4,8 --rf 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j["certified"].get<bool>());
  EXPECT_FALSE(j["conservative"].get<bool>());
}

TEST(CliAtrm, RefusesK0AtOrAboveTheStartLevelInOneLine) {
  const RunResult r = run_lyapkit("atrm --k0 100 --degrees 4");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("k0"), std::string::npos) << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
}

}  // namespace
