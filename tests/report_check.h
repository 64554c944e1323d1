// Checks shared by the report tests (tests/solvers/*_report_test.cpp): a library result's
// to_json() and report() against what the lyapkit program prints for the same input, run as a
// separate process (tests/apps/cli_runner.h). Timings differ between two runs, so the keys
// and lines that hold them are left out of the comparison.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"

namespace lyapkit::test {

// `j` without its timing keys (seconds, trm_seconds) and, for a model file, its stages'
// equations: GiNaC orders the terms of a sum by hashes that differ between two programs (this
// test and lyapkit), so their text may differ while the equations are the same.
inline nlohmann::json without_timings(nlohmann::json j) {
  j.erase("seconds");
  j.erase("trm_seconds");
  if (j.contains("stages") && j["stages"].is_object())
    for (auto& [name, stage] : j["stages"].items())
      if (stage.is_object()) stage.erase("equations");
  return j;
}

// `text` without the lines that hold a timing (they start with one of `timing_lines`) and
// without a model file's equations (lines "  dX/dt = ...", see without_timings).
inline std::string without_timing_lines(const std::string& text,
                                        const std::vector<std::string>& timing_lines) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    bool timing = false;
    for (const std::string& start : timing_lines) timing = timing || line.rfind(start, 0) == 0;
    timing = timing || (line.rfind("  d", 0) == 0 && line.find("/dt = ") != std::string::npos);
    if (!timing) out += line + "\n";
  }
  return out;
}

// The library's JSON and text equal the CLI's `lyapkit ARGS --json` and `lyapkit ARGS`.
inline void expect_cli_prints(const std::string& json_text, const std::string& report,
                              const std::string& args,
                              const std::vector<std::string>& timing_lines = {}) {
  const nlohmann::json j = nlohmann::json::parse(json_text);
  EXPECT_EQ(without_timings(j), without_timings(run_json(args + " --json"))) << args;
  const RunResult text = run_lyapkit(args);
  ASSERT_EQ(text.status, 0) << args << "\n" << text.err;
  EXPECT_EQ(without_timing_lines(report, timing_lines),
            without_timing_lines(text.out, timing_lines))
      << args;
}

}  // namespace lyapkit::test
