// Sweep records read back from a JSON Lines file (SPEC §9), for `sweep --resume`, `sweep-merge`
// and `sweep-report`.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lyapkit::cli {

// The complete records of one file, in file order.
struct SweepFile {
  std::vector<nlohmann::json> records;
  std::vector<std::string> lines;  // each record's line as written (no newline)
  std::size_t complete_bytes = 0;  // file length up to the end of the last complete record
  bool truncated = false;          // a last line cut short (no newline, or not JSON) was dropped
};

// Reads `path`. Throws Error("WHAT: PATH: ...") when the file cannot be read, and naming the
// line when a line before the last is not a record (a JSON object with a "point" object, an
// integer "index" and a "status").
SweepFile read_sweep_file(const std::string& path, const std::string& what);

// What identifies a point for --resume and sweep-merge: its keys and values, in any order.
std::string point_key(const nlohmann::json& point);

}  // namespace lyapkit::cli
