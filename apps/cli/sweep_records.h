// Sweep records read back from a JSON Lines file (SPEC §9), for `sweep --resume`, `sweep-merge`
// and `sweep-report`.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lyapkit::cli {

// The complete records of one file, in file order: record r is line r + 1.
struct SweepFile {
  std::vector<nlohmann::json> records;
  std::vector<std::string> lines;  // each record's line as written (no newline)
  std::size_t bytes = 0;           // the file's length
  bool truncated = false;          // a cut last record (no newline, not JSON) was dropped
};

// Reads `path`. Throws Error("WHAT: PATH: ...") when the file cannot be read, and naming the
// line when a line is not a record (a JSON object with a "point" object, an integer "index"
// and a "status"). Only a last line without its newline that begins as a record does
// (`{"point":`, as a sweep killed mid-write leaves it) is dropped as truncated; a complete
// record without its newline is kept.
SweepFile read_sweep_file(const std::string& path, const std::string& what);

// What identifies a point for sweep-merge: its keys and values, in any order.
std::string point_key(const nlohmann::json& point);

}  // namespace lyapkit::cli
