// The `simulate` command (SPEC §5, §7), run as a separate process: JSON contract keys, the
// issue's acceptance runs, the trace CSV, one source of truth with `zubov`, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/apps/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using namespace lyapkit::test;
using nlohmann::json;

TEST(CliSimulate, OmegaResetSynchronisesTheMediumGrid) {
  const json j = run_json("simulate --set Xc=0.36 --reset omega --fault-duration 0.27 --json");
  for (const char* key : {"synchronized", "state_at_exit", "v_at_exit", "reset_time", "trace_csv",
                          "level", "reset_fired", "lvrt", "limiter", "slips", "settled_sep_k"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["settled_sep_k"], 0);
  EXPECT_EQ(j["slips"], 0);
  EXPECT_EQ(j["slips_from"], "reset");
  EXPECT_EQ(j["limiter"], "on");
  EXPECT_TRUE(j["synchronized"].get<bool>());
  EXPECT_TRUE(j["reset_fired"].get<bool>());
  EXPECT_TRUE(j["reset_time"].is_number());
  EXPECT_EQ(j["state_at_exit"].size(), 2u);
  EXPECT_GT(j["v_at_exit"].get<double>(), j["level"].get<double>());
  EXPECT_TRUE(j["trace_csv"].is_null());
  EXPECT_EQ(j["lvrt"], "on");
}

TEST(CliSimulate, OmegaDeltaResetSynchronisesTheWeakGridAfterALongFault) {
  const json j = run_json("simulate --set Xc=0.6 --reset omega-delta --fault-duration 1.0 --json");
  EXPECT_TRUE(j["synchronized"].get<bool>());
  EXPECT_TRUE(j["reset_fired"].get<bool>());
}

TEST(CliSimulate, OmegaResetLosesTheWeakGridWithoutLvrt) {
  const json j =
      run_json("simulate --lvrt off --set Xc=0.6 --reset omega --fault-duration 0.232 --json");
  EXPECT_FALSE(j["synchronized"].get<bool>());
  EXPECT_TRUE(j["reset_fired"].get<bool>());
  EXPECT_EQ(j["lvrt"], "off");
  EXPECT_NEAR(j["reset_time"].get<double>(), 0.432, 1e-9);  // the clearing instant
}

TEST(CliSimulate, LimiterDefaultFollowsTheLvrtMode) {
  struct Mode {
    const char* flags;
    const char* lvrt;
    const char* limiter;
  };
  for (const Mode& m :
       {Mode{"", "on", "on"}, Mode{"--lvrt off", "off", "off"},
        Mode{"--lvrt off --limiter on", "off", "on"}, Mode{"--limiter off", "on", "off"}}) {
    const json j = run_json(std::string("simulate --fault-duration 0.1 ") + m.flags + " --json");
    EXPECT_EQ(j["lvrt"], m.lvrt) << m.flags;
    EXPECT_EQ(j["limiter"], m.limiter) << m.flags;
  }
}

TEST(CliSimulate, SlippedSepIsNamedInTheOutcome) {
  // X_c = 0.36, 1 s fault, ω reset: synchronised, but three turns away from the original SEP.
  const json j = run_json("simulate --set Xc=0.36 --reset omega --fault-duration 1 --json");
  EXPECT_TRUE(j["synchronized"].get<bool>());
  EXPECT_EQ(j["settled_sep_k"], 3);
  EXPECT_NE(j["outcome"].get<std::string>().find("delta_s +3*2pi, 3 pole slips"), std::string::npos)
      << j["outcome"];
}

TEST(CliSimulate, TriggerLevelIsTheZubovCommandsLevel) {
  const json sim = run_json("simulate --set Xc=0.6 --reset none --fault-duration 0.1 --json");
  const json zu = run_json("zubov --set Xc=0.6 --json");
  EXPECT_DOUBLE_EQ(sim["level"].get<double>(), zu["c"].get<double>());
}

TEST(CliSimulate, WritesTheTraceCsv) {
  const TempDir dir;
  const fs::path csv = dir.file("trace.csv");
  const json j = run_json("simulate --set Xc=0.36 --reset omega --fault-duration 0.27 --trace '" +
                          csv.string() + "' --json");
  EXPECT_EQ(j["trace_csv"], csv.string());
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t,U_c,delta,omega,f_hz,reset,lvrt,fault,i_d,i_q");
  int rows = 0, resets = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::stringstream fields(line);
    std::string field;
    for (int k = 0; k < 6; ++k) std::getline(fields, field, ',');
    resets += field == "1";
  }
  EXPECT_GT(rows, 1000);
  EXPECT_EQ(resets, 1);
}

TEST(CliSimulate, TablesByDefault) {
  const RunResult r = run_lyapkit("simulate --set Xc=0.36 --reset none --fault-duration 0.27");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("synchronised  no"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("settled on    no SEP"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("limiter       45 .. 55 Hz"), std::string::npos) << r.out;
}

TEST(CliSimulate, BadInputIsOneLineOnStderr) {
  for (const char* args :
       {"simulate --reset both --fault-duration 0.2", "simulate --reset omega",
        "simulate --fault-duration -1", "simulate --fault-duration 0.2 --lvrt maybe",
        "simulate --fault-duration 0.2 --omega-reset -100",
        "simulate --fault-duration 0.2 --set Xq=1",
        "simulate --fault-duration 0.2 --limiter maybe"}) {
    const RunResult r = run_lyapkit(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_EQ(line_count(r.err), 1) << args << ": " << r.err;
  }
}

}  // namespace
