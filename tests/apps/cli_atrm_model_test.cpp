// `lyapkit atrm --model NAME|FILE.toml` (solvers/methods/atrm.h): the 3-state LPF PLL and the
// SMIB give a region that passes the sampled level check, the prover's decision on it (certified
// only when proved, conservative only then), an eCCT below the real CCT, and a coverage of the
// simulated reference domain; the numbers are the library's; options of the built-in GFL converter
// and bad values are one stderr line.
#include <gtest/gtest.h>

#include <string>

#include "solvers/methods/atrm.h"
#include "symbolic/model/model_file.h"
#include "tests/apps/cli_runner.h"

namespace lyapkit {
namespace {

using namespace test;

const std::string kModels = std::string(LYAPKIT_SOURCE_DIR) + "/models/";

void expect_sampled_and_decided(const nlohmann::json& j, size_t states) {
  EXPECT_EQ(j.at("states").size(), states);
  EXPECT_TRUE(j.at("sampled").get<bool>()) << j.at("message");
  EXPECT_TRUE(j.at("level_sampled").get<bool>());
  ASSERT_TRUE(j.at("check_c").is_number());
  EXPECT_GE(j.at("check_c").get<double>(), j.at("level").get<double>());
  ASSERT_TRUE(j.at("ecct").is_number()) << j.at("ecct_message");
  ASSERT_TRUE(j.at("cct").is_number()) << j.at("ecct_message");
  EXPECT_LE(j.at("ecct").get<double>(), j.at("cct").get<double>());
  // `certified` is the prover's decision on {V <= level}, the certificate's at that level.
  ASSERT_TRUE(j.at("certify").is_object());
  EXPECT_EQ(j.at("certify").at("level").get<double>(), j.at("level").get<double>());
  EXPECT_EQ(j.at("decision"), j.at("certify").at("decision"));
  EXPECT_EQ(j.at("certified").get<bool>(), j.at("decision") == "certified");
  if (!j.at("certified").get<bool>()) {
    EXPECT_FALSE(j.at("conservative").get<bool>());
    EXPECT_EQ(j.at("certify")
                  .at("proof_message")
                  .get<std::string>()
                  .rfind(j.at("decision").get<std::string>() + ": ", 0),
              0u);
  }
  ASSERT_TRUE(j.at("coverage").is_number()) << j.at("coverage_note");
  EXPECT_GT(j.at("coverage").get<double>(), 0.0);
  EXPECT_LE(j.at("coverage").get<double>(), 1.0);
  EXPECT_EQ(j.at("t_s").size(), j.at("degrees").size());
  EXPECT_EQ(j.at("expansions").size(), j.at("degrees").size());
}

TEST(CliAtrmModel, ThreeStatePllWithFilterIsSampledAndDecided) {
  const std::string lpf = kModels + "gfl_pll_lpf.toml";
  const nlohmann::json j = run_json("atrm --model '" + lpf + "' --json");
  EXPECT_EQ(j.at("model"), "gfl_pll_lpf");
  expect_sampled_and_decided(j, 3);
  // The level and the reported expansion are the library's (the same deterministic computation).
  AtrmOptions o;
  o.estimate_cct = false;  // k0 and the reported expansion do not depend on the eCCT or the proof
  o.certify = false;
  const ModelFile model = ModelFile::load(lpf);
  const AtrmResult r = atrm(model.scenario(), o);
  EXPECT_EQ(j.at("k0").get<double>(), r.k0);
  EXPECT_EQ(j.at("degree").get<int>(), r.reported().degree);
}

TEST(CliAtrmModel, SmibIsSampledAndDecided) {
  const nlohmann::json j = run_json("atrm --model smib --degrees 4,6 --json");
  EXPECT_EQ(j.at("model"), "smib");
  expect_sampled_and_decided(j, 2);
}

TEST(CliAtrmModel, BadInputIsOneStderrLineNamingIt) {
  for (const auto& [args, what] : std::vector<std::pair<std::string, std::string>>{
           {"atrm --model smib --rf 2", "--rf"},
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
