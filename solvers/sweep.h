// The point list of a parameter sweep (SPEC §9): values of built-in GFL parameters (the --set
// keys of lib/gfl/params.h), from a grid or a CSV file, and its deterministic split into shards.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace lyapkit {

// Largest point list a sweep builds (10^6: the fleet studies; shard beyond that).
inline constexpr std::size_t kMaxSweepPoints = 1000000;

// One grid axis: KEY from START to STOP (included within half a step) by STEP.
struct SweepAxis {
  std::string key;
  double start = 0, stop = 0, step = 0;
};

// Points by index: values[i][k] is the value of keys[k] at point i.
struct SweepPoints {
  std::vector<std::string> keys;
  std::vector<std::vector<double>> values;
};

// Parses "KEY=START:STOP:STEP" (lib/number_text.h numbers); throws Error("sweep: grid 'TEXT':
// ...") naming the field that is missing or not a number.
SweepAxis parse_sweep_axis(const std::string& text);

// The Cartesian product of `axes`, first axis slowest. Axis values are START + i·STEP rounded
// to 12 significant digits (0.2 + 0.1 is 0.3, not 0.30000000000000004). Throws Error
// ("sweep: grid KEY: ...") for an unknown or repeated key, STEP ≤ 0, STOP < START, a START or
// STOP outside the parameter's range, or more than kMaxSweepPoints points.
SweepPoints sweep_grid(const std::vector<SweepAxis>& axes);

// Points of a CSV file: a header row of keys, then one row of numbers per point (blank lines
// skipped). Throws Error("sweep: points FILE: ...") for a missing file or one that is not a
// regular file (checked before opening it: a FIFO would block), and Error("sweep: points FILE
// line N: ...") for an unknown or repeated key, a row of the wrong width, a value that is not
// a number or outside the parameter's range, no rows, or more than kMaxSweepPoints rows.
SweepPoints read_sweep_points_csv(const std::string& path);

// The indices i < count with i mod n = k, in order (SPEC §9 --shard K/N). Throws Error
// ("sweep: shard ...") unless 0 ≤ k < n.
std::vector<std::size_t> shard_indices(std::size_t count, int k, int n);

// The record of point i (SPEC §9), one JSON line: `point` (the swept keys in order), `index` (in
// the full point list), `status` "ok", then each command's --json text (one JSON object) under
// its name, in order. Throws Error naming the field of a number that is not finite.
std::string sweep_record(const SweepPoints& points, std::size_t i,
                         const std::vector<std::pair<std::string, std::string>>& results);
// The record of point i whose `command` failed: `point`, `index`, `status` "error", `command`
// and `error` (invalid UTF-8 in it replaced).
std::string sweep_error_record(const SweepPoints& points, std::size_t i, const std::string& command,
                               const std::string& error);

}  // namespace lyapkit
