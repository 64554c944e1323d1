// `lyapkit sweep-report FILE --x KEY --y KEY [--svg FILE]`: a sweep's summary (points, errors,
// range of the real CCT and of each eCCT, in s) and their map over two swept keys, as tables
// and as an SVG figure (lib/svg_plot.h).
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "apps/cli/common.h"
#include "apps/cli/sweep_records.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/gfl/params.h"
#include "lib/svg_plot.h"

namespace lyapkit::cli {

namespace {

struct ReportCommand {
  std::string file;
  std::optional<std::string> x, y, svg;
};

// A number of the records: the real CCT of `cct`, the eCCT of each estimating command.
struct Quantity {
  std::string command, field, label;
};
const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> table = {{"cct", "cct", "CCT (cct)"},
                                              {"zubov", "ecct", "eCCT (zubov)"},
                                              {"ablm", "ecct", "eCCT (ablm)"},
                                              {"atrm", "ecct", "eCCT (atrm)"}};
  return table;
}

// The value of `q` in an ok record, if it is a number there (null: none within t_max).
std::optional<double> value_of(const nlohmann::json& record, const Quantity& q) {
  if (!record.contains(q.command) || !record[q.command].is_object()) return std::nullopt;
  const auto& result = record[q.command];
  if (!result.contains(q.field) || !result[q.field].is_number()) return std::nullopt;
  return result[q.field].get<double>();
}

std::string key_label(const std::string& key) {
  return fmt::format("{} ({})", key, param_info(key, "sweep-report").unit);
}

// Per (x, y) cell the smallest value of q (the conservative one when other keys vary too).
using Cells = std::map<std::pair<double, double>, double>;
Cells cells_of(const std::vector<nlohmann::json>& records, const Quantity& q, const std::string& x,
               const std::string& y) {
  Cells cells;
  for (const auto& r : records) {
    const auto v = value_of(r, q);
    if (!v) continue;
    const std::pair<double, double> at{r["point"][x].get<double>(), r["point"][y].get<double>()};
    const auto it = cells.find(at);
    cells[at] = it == cells.end() ? *v : std::min(it->second, *v);
  }
  return cells;
}

void print_map(const Cells& cells, const Quantity& q, const std::string& x, const std::string& y) {
  std::set<double> xs, ys;
  for (const auto& [at, v] : cells) xs.insert(at.first), ys.insert(at.second);
  fmt::print("\n{} in s: rows {}, columns {}\n{:>12}", q.label, key_label(y), key_label(x), "");
  for (double xv : xs) fmt::print(" {:>10g}", xv);
  fmt::print("\n");
  for (double yv : ys) {
    fmt::print("{:>12g}", yv);
    for (double xv : xs) {
      const auto it = cells.find({xv, yv});
      fmt::print(" {:>10}",
                 it == cells.end() ? std::string("-") : fmt::format("{:.5f}", it->second));
    }
    fmt::print("\n");
  }
}

// One panel per quantity, one line per y value: the quantity (s) against x.
SvgPlot map_plot(const std::map<std::string, Cells>& maps, const std::string& file,
                 const std::string& x, const std::string& y) {
  SvgPlot plot;
  plot.title = fmt::format("lyapkit sweep {}: CCT and eCCT over {} and {}", file, x, y);
  plot.x_label = key_label(x);
  for (const Quantity& q : quantities()) {
    if (!maps.count(q.label) || maps.at(q.label).empty()) continue;
    PlotPanel panel{q.label + ", s", {}};
    std::map<double, PlotSeries> lines;
    for (const auto& [at, v] : maps.at(q.label)) {
      PlotSeries& s = lines[at.second];
      s.label = fmt::format("{} = {:g}", y, at.second);
      s.x.push_back(at.first);
      s.y.push_back(v);
    }
    for (auto& [yv, s] : lines) panel.series.push_back(std::move(s));
    plot.panels.push_back(std::move(panel));
  }
  if (plot.panels.empty())
    throw Error("sweep-report: --svg: no CCT or eCCT in " + file + " to draw");
  return plot;
}

void run(const ReportCommand& cmd) {
  if (cmd.x.has_value() != cmd.y.has_value()) throw Error("sweep-report: give both --x and --y");
  if (cmd.svg && !cmd.x) throw Error("sweep-report: --svg needs --x KEY --y KEY");
  const SweepFile file = read_sweep_file(cmd.file, "sweep-report");
  std::size_t ok = 0;
  for (const auto& r : file.records) ok += r["status"] == "ok";
  fmt::print("sweep-report {}: {} points, {} ok, {} errors{}\n", cmd.file, file.records.size(), ok,
             file.records.size() - ok,
             file.truncated ? " (a truncated last line is left out)" : "");
  fmt::print("{:<14} {:>8} {:>12} {:>12}\n{:<14} {:>8} {:>12} {:>12}\n", "quantity", "values",
             "min", "max", "", "", "s", "s");
  for (const Quantity& q : quantities()) {
    std::vector<double> v;
    bool present = false;
    for (const auto& r : file.records) {
      present = present || r.contains(q.command);
      if (const auto x = value_of(r, q)) v.push_back(*x);
    }
    if (!present) continue;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    fmt::print("{:<14} {:>8} {:>12} {:>12}\n", q.label, v.size(),
               v.empty() ? "-" : fmt::format("{:.5f}", *lo),
               v.empty() ? "-" : fmt::format("{:.5f}", *hi));
  }
  if (!cmd.x) return;
  for (const std::string* key : {&*cmd.x, &*cmd.y}) {
    param_info(*key, "sweep-report");
    for (const auto& r : file.records)
      if (!r["point"].contains(*key) || !r["point"][*key].is_number())
        throw Error(fmt::format("sweep-report: {} is not a swept key of {} (point {})", *key,
                                cmd.file, r["point"].dump()));
  }
  std::map<std::string, Cells> maps;
  for (const Quantity& q : quantities()) {
    Cells cells = cells_of(file.records, q, *cmd.x, *cmd.y);
    if (cells.empty()) continue;
    print_map(cells, q, *cmd.x, *cmd.y);
    maps[q.label] = std::move(cells);
  }
  if (cmd.svg) {
    write_file_atomically(
        *cmd.svg, render_svg_plot(map_plot(maps, cmd.file, *cmd.x, *cmd.y), "sweep-report --svg"),
        "sweep-report --svg");
    fmt::print("\nwrote {}\n", *cmd.svg);
  }
}

}  // namespace

void register_sweep_report(CLI::App& app) {
  auto* command = app.add_subcommand(
      "sweep-report", "Summary of a sweep's JSON Lines and its CCT/eCCT map over two keys");
  auto cmd = std::make_shared<ReportCommand>();
  command->add_option("file", cmd->file, "JSON Lines of `lyapkit sweep`")->required();
  command->add_option("--x", cmd->x, "Swept key along the map's x axis");
  command->add_option("--y", cmd->y, "Swept key of the map's rows (one line each in the SVG)");
  command->add_option("--svg", cmd->svg, "Write the map as an SVG figure (gnuplot)");
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli
