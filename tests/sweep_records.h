// Reading `lyapkit sweep` output (SPEC §9) in tests: records of a JSON Lines file, a record
// without its wall-clock timings (the "seconds" fields, which differ between runs), and the
// check of a record against the direct command.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"

namespace lyapkit::test {

// Every line of `path` as JSON; a line that does not parse fails the test.
inline std::vector<nlohmann::json> read_records(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<nlohmann::json> records;
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << path << ": not JSON: " << line;
    records.push_back(std::move(j));
  }
  return records;
}

// `j` with every "seconds" member removed, at any depth.
inline nlohmann::json without_timings(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("seconds");
    for (auto& [key, value] : j.items()) value = without_timings(value);
  }
  if (j.is_array())
    for (auto& value : j) value = without_timings(value);
  return j;
}

// Expects the two files to hold the same records, line for line, timings aside.
inline void expect_same_records(const std::vector<nlohmann::json>& got,
                                const std::vector<nlohmann::json>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_EQ(without_timings(got[i]), without_timings(want[i])) << "line " << i + 1;
}

// Expects the record's `cct` to be the output of `lyapkit cct --set KEY=VALUE ... --json` for its
// point, timings aside.
inline void expect_direct_cct(const nlohmann::json& record) {
  std::string sets;
  for (const auto& [key, value] : record["point"].items())
    sets += " --set " + key + "=" + value.dump();
  EXPECT_EQ(without_timings(record["cct"]), without_timings(run_json("cct --json" + sets)))
      << record["point"];
}

}  // namespace lyapkit::test
