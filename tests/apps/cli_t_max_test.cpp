// `--t-max` on every command with a CCT or eCCT (zubov, certify, atrm, ablm; built-in and
// --model): at R_f = 23.2 ohm the fault-on trajectory creeps past the fault stage's saddle-node,
// and the real CCT is above 2 s (checked here by simulating the clearing on both sides of it).
// With --t-max 5 each command finds it and its eCCT; without, eCCT and CCT are null and the
// message says why, never "conservative".
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "solvers/flow/cct.h"
#include "tests/apps/cli_runner.h"
#include "tests/flow_fixtures.h"

namespace lyapkit {
namespace {

using namespace lyapkit::test;

constexpr double kRf = 23.2;              // ohm
constexpr double kSimulationStep = 1e-3;  // s, either side of the CCT
const std::string kGflFile = LYAPKIT_SOURCE_DIR "/models/gfl.toml";

// The real CCT above 2 s, by simulation: clearing just before it settles, just after it not.
double long_cct() {
  const nlohmann::json j = run_json("cct --rf 23.2 --t-max 5 --json");
  const double cct = j.at("cct").get<double>();
  Params p;
  p.Rf_ohm = kRf;
  const GflModel model(p);
  CctOptions o;
  o.t_max = 5.0;
  EXPECT_GT(cct, 2.0);
  EXPECT_TRUE(stable_after_clearing(gfl_scenario(model), cct - kSimulationStep, o));
  EXPECT_FALSE(stable_after_clearing(gfl_scenario(model), cct + kSimulationStep, o));
  return cct;
}

// The commands with an eCCT, on the built-in model and on models/gfl.toml (the same system),
// and whether their estimate is a proved region's (conservative when eCCT <= CCT).
struct Command {
  std::string args;
  bool proved;
};
const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"zubov --rf 23.2", true},
      {"certify --rf 23.2", true},
      {"atrm --rf 23.2", true},
      {"ablm --rf 23.2", false},
      {"zubov --model '" + kGflFile + "' --set Rf_ohm=23.2", true},
      {"certify --model '" + kGflFile + "' --set Rf_ohm=23.2", true},
  };
  return list;
}

TEST(CliTMax, ACctBeyondTwoSecondsIsFoundWithTMax) {
  const double cct = long_cct();
  for (const Command& c : commands()) {
    const nlohmann::json j = run_json(c.args + " --t-max 5 --json");
    ASSERT_TRUE(j.at("cct").is_number()) << c.args << ": " << j.at("ecct_message");
    EXPECT_NEAR(j.at("cct").get<double>(), cct, 1e-9) << c.args;
    ASSERT_TRUE(j.at("ecct").is_number()) << c.args << ": " << j.at("ecct_message");
    EXPECT_GT(j.at("ecct").get<double>(), 2.0) << c.args;
    if (c.proved) {
      EXPECT_LE(j.at("ecct").get<double>(), cct) << c.args;
      EXPECT_TRUE(j.at("conservative").get<bool>()) << c.args;
    } else {
      EXPECT_FALSE(j.at("conservative").get<bool>()) << c.args;  // ABLM is never conservative
    }
  }
}

TEST(CliTMax, WithoutItTheEstimateIsNullWithTheReason) {
  for (const Command& c : commands()) {
    const nlohmann::json j = run_json(c.args + " --json");
    EXPECT_TRUE(j.at("ecct").is_null()) << c.args;
    EXPECT_TRUE(j.at("cct").is_null()) << c.args;
    EXPECT_FALSE(j.at("conservative").get<bool>()) << c.args;
    const std::string why = j.at("ecct_message").get<std::string>();
    for (const char* part : {"no eCCT", "t_max = 2 s", "not known to be conservative"})
      EXPECT_NE(why.find(part), std::string::npos) << c.args << ": " << why;
  }
}

TEST(CliTMax, ABadTMaxIsOneLineNamingIt) {
  for (const char* command : {"zubov", "certify", "atrm", "ablm", "atrm --model smib"})
    for (const char* bad : {"0", "-1", "101"}) {
      const RunResult r = run_lyapkit(std::string(command) + " --t-max " + bad + " --json");
      EXPECT_EQ(r.status, 1) << command << " " << bad;
      EXPECT_EQ(line_count(r.err), 1) << r.err;
      EXPECT_NE(r.err.find("t_max must be in (0, 100] s"), std::string::npos) << r.err;
      EXPECT_EQ(r.out, "") << command;
    }
}

}  // namespace
}  // namespace lyapkit
