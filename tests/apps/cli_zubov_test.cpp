// The `zubov` and `ablm` commands (SPEC §7), run as separate processes: JSON contract keys,
// Table III / Table II behaviour at R_f = 1 ohm, the ABLM not-conservative label, bad input.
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

RunResult run_lyapkit(const std::string& args) {
  static int counter = 0;
  const fs::path dir =
      fs::temp_directory_path() /
      ("lyapkit_cli_zubov_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::create_directories(dir);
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
  const RunResult r = run_lyapkit(args);
  EXPECT_EQ(r.status, 0) << args << "\nstderr: " << r.err;
  EXPECT_EQ(r.err, "") << args;
  json j;
  try {
    j = json::parse(r.out);
  } catch (const json::parse_error& e) {
    ADD_FAILURE() << args << ": stdout is not one JSON value: " << e.what() << "\n" << r.out;
  }
  return j;
}

// SPEC §4: with q = (1, 0, 0.05) at M = 16 estimates within 1% of the real CCT are reachable.
constexpr double kZubovErrorBound = 0.01;

TEST(CliZubov, JsonHasTheContractKeysAndAConservativeEstimate) {
  const json j = run_json("zubov --degree 16 --phi 1,0,0.05 --rf 1 --json");
  for (const char* key :
       {"degree", "c", "ecct", "cct", "error", "conservative", "coefficients", "seconds"})
    EXPECT_TRUE(j.contains(key)) << "missing key " << key;
  EXPECT_EQ(j["degree"], 16);
  EXPECT_GT(j["c"].get<double>(), 0.0);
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

TEST(CliZubov, BadInputExitsNonZeroNamingIt) {
  const std::pair<const char*, const char*> cases[] = {
      {"zubov --degree 50", "--degree"},
      {"zubov --phi 1,0", "--phi"},
      {"zubov --form x", "--form"},
      {"zubov --rf -1", "--rf"},
      {"zubov --degrees 8:4", "--degrees"},
      {"ablm --approx foo", "--approx"},
      {"ablm --rf 0", "--rf"},
  };
  for (const auto& [args, name] : cases) {
    const RunResult r = run_lyapkit(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_NE(r.err.find(name), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

}  // namespace
