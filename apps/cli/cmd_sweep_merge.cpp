// `lyapkit sweep-merge FILE... [--out FILE]`: the shards of one sweep (SPEC §9) as one JSON Lines
// file, each point once, in point-index order (the order of an unsharded `--threads 1` run).
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <map>

#include "apps/cli/common.h"
#include "apps/cli/sweep_records.h"
#include "lib/atomic_file.h"
#include "lib/error.h"

namespace lyapkit::cli {

namespace {

struct MergeCommand {
  std::vector<std::string> files;
  std::optional<std::string> out;
};

void run(const MergeCommand& cmd) {
  std::map<std::size_t, std::pair<std::string, std::string>> by_index;  // index -> (line, file)
  std::map<std::string, std::string> seen;                              // point -> file
  for (const std::string& path : cmd.files) {
    const SweepFile file = read_sweep_file(path, "sweep-merge");
    if (file.truncated)
      throw Error(
          fmt::format("sweep-merge: {} ends in a truncated line: complete that shard "
                      "with `lyapkit sweep ... --resume` first",
                      path));
    for (std::size_t r = 0; r < file.records.size(); ++r) {
      const nlohmann::json& record = file.records[r];
      const std::string key = point_key(record["point"]);
      const auto index = record["index"].get<std::size_t>();
      if (seen.count(key) || by_index.count(index))
        throw Error(fmt::format("sweep-merge: point {} (index {}) is in {} and in {}", key, index,
                                seen.count(key) ? seen[key] : by_index[index].second, path));
      seen[key] = path;
      by_index[index] = {file.lines[r], path};
    }
  }
  std::string text;
  for (const auto& [index, line] : by_index) text += line.first + "\n";
  if (cmd.out)
    write_file_atomically(*cmd.out, text, "sweep-merge --out");
  else
    std::cout << text << std::flush;
}

}  // namespace

void register_sweep_merge(CLI::App& app) {
  auto* command = app.add_subcommand(
      "sweep-merge", "Merge the JSON Lines shards of one sweep, each point once, by point index");
  auto cmd = std::make_shared<MergeCommand>();
  command->add_option("files", cmd->files, "Shard files (JSON Lines of `lyapkit sweep`)")
      ->required();
  command->add_option("--out", cmd->out, "Merged file (default: stdout)");
  command->callback([cmd] { run(*cmd); });
}

}  // namespace lyapkit::cli
