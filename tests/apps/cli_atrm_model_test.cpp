// `lyapkit atrm --model NAME|FILE.toml` (solvers/atrm_n.h): the 3-state LPF PLL and the SMIB give
// a certified region with a verified level check, a conservative eCCT against the real CCT, and
// a coverage of the simulated reference domain; the numbers are the library's; options of the
// built-in GFL converter and bad values are one stderr line.
#include <gtest/gtest.h>

#include <string>

#include "solvers/atrm_n.h"
#include "tests/apps/cli_runner.h"

namespace lyapkit {
namespace {

using namespace test;

const std::string kModels = std::string(LYAPKIT_SOURCE_DIR) + "/models/";

void expect_certified_and_conservative(const nlohmann::json& j, size_t states) {
  EXPECT_EQ(j.at("states").size(), states);
  EXPECT_TRUE(j.at("certified").get<bool>()) << j.at("message");
  EXPECT_TRUE(j.at("level_verified").get<bool>());
  ASSERT_TRUE(j.at("check_c").is_number());
  EXPECT_GE(j.at("check_c").get<double>(), j.at("level").get<double>());
  ASSERT_TRUE(j.at("ecct").is_number()) << j.at("ecct_message");
  ASSERT_TRUE(j.at("cct").is_number()) << j.at("ecct_message");
  EXPECT_LE(j.at("ecct").get<double>(), j.at("cct").get<double>());
  EXPECT_TRUE(j.at("conservative").get<bool>());
  ASSERT_TRUE(j.at("coverage").is_number()) << j.at("coverage_note");
  EXPECT_GT(j.at("coverage").get<double>(), 0.0);
  EXPECT_LE(j.at("coverage").get<double>(), 1.0);
  EXPECT_EQ(j.at("t_s").size(), j.at("degrees").size());
  EXPECT_EQ(j.at("expansions").size(), j.at("degrees").size());
}

TEST(CliAtrmModel, ThreeStatePllWithFilterIsCertifiedAndConservative) {
  const std::string lpf = kModels + "gfl_pll_lpf.toml";
  const nlohmann::json j = run_json("atrm --model '" + lpf + "' --json");
  EXPECT_EQ(j.at("model"), "gfl_pll_lpf");
  expect_certified_and_conservative(j, 3);
  // The level and the reported expansion are the library's (the same deterministic computation).
  const AtrmNResult r = atrm_n(ModelFile::load(lpf));
  EXPECT_EQ(j.at("k0").get<double>(), r.k0);
  EXPECT_EQ(j.at("degree").get<int>(), r.reported().degree);
}

TEST(CliAtrmModel, SmibIsCertifiedAndConservative) {
  const nlohmann::json j = run_json("atrm --model smib --degrees 4,6 --json");
  EXPECT_EQ(j.at("model"), "smib");
  expect_certified_and_conservative(j, 2);
}

TEST(CliAtrmModel, BadInputIsOneStderrLineNamingIt) {
  for (const auto& [args, what] : std::vector<std::pair<std::string, std::string>>{
           {"atrm --model smib --rf 2", "--rf"},
           {"atrm --model smib --certify", "--certify"},
           {"atrm --model smib --config '" + kModels + "smib.toml'", "--config"},
           {"atrm --model smib --v0 1,0", "v0 takes the 3 coefficients"},
           {"atrm --model smib --v0 1,0,1", "v0 needs k0"},
           {"atrm --model smib --degrees 31", "degrees must be 2..30"},
           {"atrm --model smib --margin 2", "margin"},
           {"atrm --model no_such_model", "no_such_model"}}) {
    const RunResult r = run_lyapkit(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << ": " << r.err;
  }
}

}  // namespace
}  // namespace lyapkit
