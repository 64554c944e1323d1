// The lyapkit command-line program (SPEC §7), run as a separate process: bad input gives a
// non-zero exit and one stderr line naming the input; --json gives one JSON object and
// nothing else on stdout, with the contract's keys and numbers checked independently.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using namespace lyapkit::test;
using nlohmann::json;

void expect_keys(const json& j, const std::vector<std::string>& keys) {
  for (const auto& key : keys) EXPECT_TRUE(j.contains(key)) << "missing key " << key;
}

// Table VI (SPEC §1), restated here so the checks do not go through the library.
const std::complex<double> kZl{0.5, 5.0}, kZg{0.0, 0.12}, kZc{0.0, 0.36};
constexpr double kUg = 1.1, kKi = 100.0, kIc = 1.0, kPhiI = 0.0;

// The program prints doubles with 17 significant digits; the test recomputes the same
// formulas in a different order, so only rounding differs.
constexpr double kRecomputeTolerance = 1e-12;
// SPEC §1: the switching-jump model reproduces the paper's Real CCT (Table II) to about
// 0.3%; 0.5% leaves room for the bisection tolerance.
constexpr double kPaperCctRelTolerance = 0.005;
constexpr double kPaperRealCctRf1 = 0.2235;  // s, paper Table II, R_f = 1 ohm

// One bad input: the arguments (shell text; "{toml}" is replaced by the path of a temp file
// holding `toml`) and a piece of text the stderr line must contain.
struct BadInput {
  std::string args;
  std::string expected_in_stderr;
  std::string toml = "";  // written to a temp file when not empty
};

const std::vector<BadInput>& bad_inputs() {
  static const std::vector<BadInput> table = {
      {"model --set Ic=5", "no equilibrium"},
      {"model --set Ki=-1", "Ki"},
      {"model --set Kp=-3", "Kp"},
      {"model --set Xg=0 --set Rg=0", "Zg"},
      {"model --set Xl=0 --set Rl=0", "Zl"},
      {"model --set Xc=abc", "Xc"},
      {"model --set Xc=", "Xc"},
      {"model --set Foo=1", "Foo"},
      {"model --set Xc", "Xc"},
      {"model --config /nonexistent.toml", "/nonexistent.toml"},
      {"model --config {toml}", "Foo", "Xc = 0.6\nFoo = 1.0\n"},  // unknown key
      {"model --config {toml}", "Xc", "Xc = \"0.6\"\n"},          // string value
      {"model --config {toml}", "params.toml", "Xc = = 0.6\n"},   // syntax error
      {"cct --rf -1", "--rf"},
      {"cct --rf 0", "--rf"},
      {"sd --step 0", "omega_cr: step must be a finite number >= 0.001 rad/s"},
      {"sd --los-tolerance 2", "omega_cr: los_tolerance must be in (0, 1)"},
      {"frobnicate", "frobnicate"},
      {"model --frobnicate", "--frobnicate"},
  };
  return table;
}

TEST(Cli, BadInputExitsNonZeroWithOneStderrLineNamingIt) {
  for (const BadInput& bad : bad_inputs()) {
    const TempDir dir;
    std::string args = bad.args;
    if (!bad.toml.empty()) {
      const fs::path toml = dir.file("params.toml");
      write_text(toml, bad.toml);
      args.replace(args.find("{toml}"), 6, "'" + toml.string() + "'");
    }
    SCOPED_TRACE("lyapkit " + args);
    const RunResult r = run_lyapkit(args);
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(r.out, "");
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "stderr is not one line:\n" << r.err;
    EXPECT_NE(r.err.find(bad.expected_in_stderr), std::string::npos)
        << "stderr does not mention '" << bad.expected_in_stderr << "': " << r.err;
  }
}

TEST(Cli, ModelJsonMatchesAnIndependentComputation) {
  const json j = run_json("model --json");
  expect_keys(j, {"sep", "uep", "Pm", "Pe", "D", "theta1", "theta2", "scr"});

  // SPEC §1, pre-fault stage.
  const std::complex<double> zeq1 = kZl / (kZg + kZl);
  const std::complex<double> zeq2 = kZl * kZg / (kZl + kZg) + kZc;
  const double theta1 = std::arg(zeq1), theta2 = std::arg(zeq2);
  const double pm = kKi * std::abs(zeq2) * kIc * std::sin(theta2 + kPhiI);
  const double pe = kKi * std::abs(zeq1) * kUg;
  EXPECT_NEAR(j["scr"].get<double>(), 1.0 / std::abs(zeq2), kRecomputeTolerance);
  EXPECT_NEAR(j["theta1"].get<double>(), theta1, kRecomputeTolerance);
  EXPECT_NEAR(j["theta2"].get<double>(), theta2, kRecomputeTolerance);
  EXPECT_NEAR(j["Pm"].get<double>(), pm, kRecomputeTolerance * pm);
  EXPECT_NEAR(j["Pe"].get<double>(), pe, kRecomputeTolerance * pe);
  EXPECT_NEAR(j["sep"][0].get<double>(), theta1 + std::asin(pm / pe), kRecomputeTolerance);
  // ...and consistent with the numbers printed beside it.
  EXPECT_NEAR(j["sep"][0].get<double>(),
              j["theta1"].get<double>() + std::asin(j["Pm"].get<double>() / j["Pe"].get<double>()),
              kRecomputeTolerance);
  EXPECT_EQ(j["sep"][1].get<double>(), 0.0);
}

TEST(Cli, ConfigFileGivesTheSameModelAsSet) {
  const TempDir dir;
  const fs::path toml = dir.file("xc.toml");
  write_text(toml, "# Table VI with a weaker grid\nXc = 0.6\n");
  const std::string config = "--config '" + toml.string() + "'";

  const json from_file = run_json("model --json " + config);
  const json from_set = run_json("model --json --set Xc=0.6");
  EXPECT_EQ(from_file, from_set);
  EXPECT_EQ(from_file["params"]["Xc"].get<double>(), 0.6);
  EXPECT_NE(from_file, run_json("model --json"));
}

TEST(Cli, SetOverridesConfig) {
  const TempDir dir;
  const fs::path toml = dir.file("xc.toml");
  write_text(toml, "Xc = 0.6\n");
  const json overridden = run_json("model --json --config '" + toml.string() + "' --set Xc=0.24");
  EXPECT_EQ(overridden, run_json("model --json --set Xc=0.24"));
  EXPECT_EQ(overridden["params"]["Xc"].get<double>(), 0.24);
}

TEST(Cli, CctJsonIsNearThePaperRealCct) {
  const json j = run_json("cct --rf 1 --json");
  expect_keys(j, {"cct", "rf_ohm"});
  EXPECT_EQ(j["rf_ohm"].get<double>(), 1.0);
  ASSERT_TRUE(j["cct"].is_number()) << j.dump();
  EXPECT_NEAR(j["cct"].get<double>(), kPaperRealCctRf1, kPaperCctRelTolerance * kPaperRealCctRf1);
}

TEST(Cli, SdJsonAtWeakGridHasNoStrictOmegaCr) {
  const json j = run_json("sd --set Xc=0.6 --json");
  expect_keys(j, {"boundary", "omega_cr", "omega_cr_practical", "omega_cr_bracket", "los_fraction",
                  "area"});
  EXPECT_TRUE(j["omega_cr"].is_null()) << j["omega_cr"];  // SPEC §2: no ω_cr at X_c = 0.6
  EXPECT_TRUE(j["omega_cr_practical"].is_null() || j["omega_cr_practical"].is_number());
  EXPECT_TRUE(j["omega_cr_bracket"].is_array());
  EXPECT_EQ(j["omega_cr_bracket"].size(), 2u);

  ASSERT_TRUE(j["boundary"].is_array());
  EXPECT_FALSE(j["boundary"].empty());
  for (const json& line : j["boundary"]) {
    ASSERT_TRUE(line.is_array());
    EXPECT_GE(line.size(), 2u);  // a polyline has at least one segment
    for (const json& point : line) {
      ASSERT_TRUE(point.is_array());
      ASSERT_EQ(point.size(), 2u);
      EXPECT_TRUE(point[0].is_number() && point[1].is_number());
    }
  }
  ASSERT_TRUE(j["los_fraction"].is_array());
  EXPECT_FALSE(j["los_fraction"].empty());
  for (const json& row : j["los_fraction"]) {
    ASSERT_TRUE(row.is_array());
    ASSERT_EQ(row.size(), 2u);
    EXPECT_TRUE(row[0].is_number());
    // null marks a line clipped by the box; otherwise a share of one 2π period.
    if (!row[1].is_null()) {
      EXPECT_GE(row[1].get<double>(), 0.0);
      EXPECT_LE(row[1].get<double>(), 1.0);
    }
  }
  EXPECT_GT(j["area"].get<double>(), 0.0);
}

TEST(Cli, SdCsvWritesHeaderAndAtLeastFourCurves) {
  const TempDir dir;
  const fs::path csv = dir.file("boundary.csv");
  const RunResult r = run_lyapkit("sd --csv '" + csv.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(csv);
  ASSERT_TRUE(in.good()) << csv;
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("curve,", 0), 0u) << header;
  std::set<std::string> curves;
  int rows = 0;
  for (std::string line; std::getline(in, line); ++rows)
    curves.insert(line.substr(0, line.find(',')));
  EXPECT_GE(curves.size(), 4u);  // both branches of both neighbouring UEPs (SPEC §2)
  EXPECT_GT(rows, static_cast<int>(curves.size()));
}

}  // namespace
