// Reading `lyapkit sweep` output (SPEC §9) in tests: records of a JSON Lines file, and a
// record without its wall-clock timings (the "seconds" fields), which differ between runs.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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

}  // namespace lyapkit::test
