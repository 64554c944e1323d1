// The `simulate` command (SPEC §5, §7), run as a separate process: JSON contract keys, the
// issue's acceptance runs, the trace CSV, one source of truth with `zubov`, bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RunResult {
  int status = -1;
  std::string out, err;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path scratch_dir() {
  static int counter = 0;
  const fs::path dir =
      fs::temp_directory_path() /
      ("lyapkit_cli_simulate_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::create_directories(dir);
  return dir;
}

RunResult run_lyapkit(const std::string& args) {
  const fs::path dir = scratch_dir();
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const std::string command =
      "'" LYAPKIT_BIN "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int raw = std::system(command.c_str());
  RunResult r;
  r.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  std::error_code ignored;
  fs::remove_all(dir, ignored);
  return r;
}

json run_json(const std::string& args) {
  const RunResult r = run_lyapkit(args + " --json");
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  return json::parse(r.out);
}

TEST(CliSimulate, OmegaResetSynchronisesTheMediumGrid) {
  const json j = run_json("simulate --set Xc=0.36 --reset omega --fault-duration 0.27");
  for (const char* key : {"synchronized", "state_at_exit", "v_at_exit", "reset_time", "trace_csv",
                          "level", "reset_fired", "lvrt"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["synchronized"].get<bool>());
  EXPECT_TRUE(j["reset_fired"].get<bool>());
  EXPECT_TRUE(j["reset_time"].is_number());
  EXPECT_EQ(j["state_at_exit"].size(), 2u);
  EXPECT_GT(j["v_at_exit"].get<double>(), j["level"].get<double>());
  EXPECT_TRUE(j["trace_csv"].is_null());
  EXPECT_EQ(j["lvrt"], "on");
}

TEST(CliSimulate, OmegaDeltaResetSynchronisesTheWeakGridAfterALongFault) {
  const json j = run_json("simulate --set Xc=0.6 --reset omega-delta --fault-duration 1.0");
  EXPECT_TRUE(j["synchronized"].get<bool>());
  EXPECT_TRUE(j["reset_fired"].get<bool>());
}

TEST(CliSimulate, OmegaResetLosesTheWeakGridWithoutLvrt) {
  const json j = run_json("simulate --lvrt off --set Xc=0.6 --reset omega --fault-duration 0.232");
  EXPECT_FALSE(j["synchronized"].get<bool>());
  EXPECT_TRUE(j["reset_fired"].get<bool>());
  EXPECT_EQ(j["lvrt"], "off");
  EXPECT_NEAR(j["reset_time"].get<double>(), 0.432, 1e-9);  // the clearing instant
}

TEST(CliSimulate, TriggerLevelIsTheZubovCommandsLevel) {
  const json sim = run_json("simulate --set Xc=0.6 --reset none --fault-duration 0.1");
  const json zu = run_json("zubov --set Xc=0.6");
  EXPECT_DOUBLE_EQ(sim["level"].get<double>(), zu["c"].get<double>());
}

TEST(CliSimulate, WritesTheTraceCsv) {
  const fs::path dir = scratch_dir();
  const fs::path csv = dir / "trace.csv";
  const json j = run_json("simulate --set Xc=0.36 --reset omega --fault-duration 0.27 --trace '" +
                          csv.string() + "'");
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
  std::error_code ignored;
  fs::remove_all(dir, ignored);
}

TEST(CliSimulate, TablesByDefault) {
  const RunResult r = run_lyapkit("simulate --set Xc=0.36 --reset none --fault-duration 0.27");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("synchronised  no"), std::string::npos) << r.out;
}

TEST(CliSimulate, BadInputIsOneLineOnStderr) {
  for (const char* args :
       {"simulate --reset both --fault-duration 0.2", "simulate --reset omega",
        "simulate --fault-duration -1", "simulate --fault-duration 0.2 --lvrt maybe",
        "simulate --fault-duration 0.2 --omega-reset -100",
        "simulate --fault-duration 0.2 --set Xq=1"}) {
    const RunResult r = run_lyapkit(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

}  // namespace
