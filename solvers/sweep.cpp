#include "solvers/sweep.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "lib/error.h"
#include "lib/gfl/params.h"
#include "lib/number_text.h"
#include "solvers/report_json_internal.h"

namespace lyapkit {

namespace {

// Throws Error naming `where` when `keys` repeats a key or holds one --set does not know.
void check_keys(const std::vector<std::string>& keys, const std::string& where) {
  std::set<std::string> seen;
  for (const std::string& key : keys) {
    param_info(key, where);
    if (!seen.insert(key).second) throw Error(fmt::format("{}: key {} is given twice", where, key));
  }
}

double round_12_digits(double v) { return std::stod(fmt::format("{:.12g}", v)); }

}  // namespace

SweepAxis parse_sweep_axis(const std::string& text) {
  const std::string where = fmt::format("sweep: grid '{}'", text);
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw Error(where + ": expected KEY=START:STOP:STEP");
  const auto parts = split_items(text.substr(eq + 1), where, ':');
  if (parts.size() != 3) throw Error(where + ": expected KEY=START:STOP:STEP");
  SweepAxis axis;
  axis.key = text.substr(0, eq);
  axis.start = parse_decimal(parts[0], where + " START");
  axis.stop = parse_decimal(parts[1], where + " STOP");
  axis.step = parse_decimal(parts[2], where + " STEP");
  return axis;
}

SweepPoints sweep_grid(const std::vector<SweepAxis>& axes) {
  if (axes.empty()) throw Error("sweep: grid: no axis given");
  SweepPoints points;
  for (const SweepAxis& a : axes) points.keys.push_back(a.key);
  check_keys(points.keys, "sweep: grid");
  std::vector<std::vector<double>> axis_values;
  double total = 1;
  for (const SweepAxis& a : axes) {
    const std::string where = "sweep: grid " + a.key;
    if (!(a.step > 0)) throw Error(fmt::format("{}: STEP must be > 0, got {:g}", where, a.step));
    if (a.stop < a.start)
      throw Error(fmt::format("{}: STOP {:g} is below START {:g}", where, a.stop, a.start));
    const ParamInfo& info = param_info(a.key, where);
    check_param_range(info, a.start, where + " START");
    check_param_range(info, a.stop, where + " STOP");
    const double n = std::floor((a.stop - a.start) / a.step + 0.5) + 1;
    total *= n;
    if (total > static_cast<double>(kMaxSweepPoints))
      throw Error(fmt::format("{}: the grid has more than {} points (shard a larger study)", where,
                              kMaxSweepPoints));
    std::vector<double> values;
    for (int i = 0; i < static_cast<int>(n); ++i) {
      const double v = round_12_digits(a.start + i * a.step);
      check_param_range(info, v, where);
      values.push_back(v);
    }
    axis_values.push_back(std::move(values));
  }
  // Row-major product: the last axis runs fastest.
  std::vector<std::size_t> at(axes.size(), 0);
  for (std::size_t i = 0; i < static_cast<std::size_t>(total); ++i) {
    std::vector<double> row;
    for (std::size_t k = 0; k < axes.size(); ++k) row.push_back(axis_values[k][at[k]]);
    points.values.push_back(std::move(row));
    for (std::size_t k = axes.size(); k-- > 0;) {
      if (++at[k] < axis_values[k].size()) break;
      at[k] = 0;
    }
  }
  return points;
}

SweepPoints read_sweep_points_csv(const std::string& path) {
  const std::string where = fmt::format("sweep: points {}", path);
  // Before opening it: opening a FIFO blocks until a writer comes, a device may never end.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw Error(where + ": not a regular file (a FIFO, device or folder is refused)");
  std::ifstream in(path);
  if (!in) throw Error(where + ": cannot open the file");
  SweepPoints points;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string at = fmt::format("{} line {}", where, line_number);
    auto items = split_items(line, at, ',');
    for (auto& item : items) {  // spaces around a field are allowed
      const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
      item = b == std::string::npos ? std::string() : item.substr(b, e - b + 1);
    }
    if (points.keys.empty()) {
      points.keys = items;
      check_keys(points.keys, at);
      continue;
    }
    if (items.size() != points.keys.size())
      throw Error(fmt::format("{}: {} values for {} keys", at, items.size(), points.keys.size()));
    if (points.values.size() == kMaxSweepPoints)
      throw Error(fmt::format("{}: more than {} points (split the file)", where, kMaxSweepPoints));
    std::vector<double> row;
    for (std::size_t k = 0; k < items.size(); ++k) {
      const std::string field = fmt::format("{} {}", at, points.keys[k]);
      const double v = parse_decimal(items[k], field);
      check_param_range(param_info(points.keys[k], field), v, field);
      row.push_back(v);
    }
    points.values.push_back(std::move(row));
  }
  if (points.values.empty()) throw Error(where + ": no points (a header row of keys, then rows)");
  return points;
}

std::vector<std::size_t> shard_indices(std::size_t count, int k, int n) {
  if (n < 1 || k < 0 || k >= n)
    throw Error(fmt::format("sweep: shard {}/{}: K/N needs 0 <= K < N", k, n));
  std::vector<std::size_t> indices;
  for (std::size_t i = static_cast<std::size_t>(k); i < count; i += static_cast<std::size_t>(n))
    indices.push_back(i);
  return indices;
}

namespace {

// A record's first fields: `point` and `index`.
nlohmann::ordered_json record_head(const SweepPoints& points, std::size_t i) {
  nlohmann::ordered_json point = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < points.keys.size(); ++k) point[points.keys[k]] = points.values[i][k];
  return {{"point", point}, {"index", i}};
}

}  // namespace

std::string sweep_record(const SweepPoints& points, std::size_t i,
                         const std::vector<std::pair<std::string, std::string>>& results) {
  nlohmann::ordered_json record = record_head(points, i);
  record["status"] = "ok";
  for (const auto& [name, json] : results) record[name] = nlohmann::ordered_json::parse(json);
  return internal::ordered_json_text(record);
}

std::string sweep_error_record(const SweepPoints& points, std::size_t i, const std::string& command,
                               const std::string& error) {
  nlohmann::ordered_json record = record_head(points, i);
  record["status"] = "error";
  record["command"] = command;
  record["error"] = error;
  return internal::ordered_json_text(record);
}

}  // namespace lyapkit
