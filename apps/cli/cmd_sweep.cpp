// `lyapkit sweep`: runs commands over a grid or list of parameter points and writes one JSON
// line per point (SPEC §9). Each point runs the command through its own CLI code with
// `--json --set KEY=VALUE ...`, so a result is exactly that command's --json object.
#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include "apps/cli/common.h"
#include "apps/cli/sweep_records.h"
#include "apps/cli/worker_pool.h"
#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/number_text.h"
#include "solvers/sweep.h"

namespace lyapkit::cli {

namespace {

// The commands a sweep can run per point, by name.
const std::map<std::string, void (*)(CLI::App&)>& point_commands() {
  static const std::map<std::string, void (*)(CLI::App&)> table = {
      {"ablm", register_ablm},       {"atrm", register_atrm}, {"cct", register_cct},
      {"certify", register_certify}, {"sd", register_sd},     {"zubov", register_zubov}};
  return table;
}

std::string command_names() {
  std::string names;
  for (const auto& [name, add] : point_commands()) names += (names.empty() ? "" : ", ") + name;
  return names;
}

struct SweepCommand {
  std::optional<std::string> config;
  std::vector<std::string> sets;
  std::vector<std::string> grids;
  std::optional<std::string> points_file;
  std::string what = "cct";
  std::optional<std::string> out;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::optional<std::string> shard;
  bool resume = false;
  bool progress = false;
};

// One command of --what and the options of the sweep's command line it takes.
struct PointCommand {
  std::string name;
  std::vector<std::string> options;
};

// The arguments (in order) that run `command` at one point: the sweep's --config and --set,
// then the point's values, then the command's own options.
std::vector<std::string> command_arguments(const SweepCommand& cmd, const PointCommand& command,
                                           const std::vector<std::string>& point_sets) {
  std::vector<std::string> args = {command.name, "--json"};
  if (cmd.config) args.insert(args.end(), {"--config", *cmd.config});
  for (const std::string& s : cmd.sets) args.insert(args.end(), {"--set", s});
  for (const std::string& s : point_sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), command.options.begin(), command.options.end());
  return args;
}

// Splits the options the sweep does not know into groups (an option and the values after it)
// and gives each group to every --what command that has the option. Throws Error naming an
// option no chosen command takes, or one the sweep sets itself.
std::vector<PointCommand> point_commands_of(const std::vector<std::string>& what,
                                            const std::vector<std::string>& extras) {
  std::vector<PointCommand> commands;
  std::vector<CLI::App> apps(what.size());
  for (std::size_t k = 0; k < what.size(); ++k) {
    point_commands().at(what[k])(apps[k]);
    commands.push_back({what[k], {}});
  }
  for (std::size_t i = 0; i < extras.size();) {
    const std::string& option = extras[i];
    if (option.rfind("--", 0) != 0)
      throw Error(
          fmt::format("sweep: unexpected argument '{}' (command options start with --)", option));
    std::size_t end = i + 1;
    while (end < extras.size() && extras[end].rfind("--", 0) != 0) ++end;
    const std::string name = option.substr(0, option.find('='));
    if (name == "--json" || name == "--model")
      throw Error(
          fmt::format("sweep: {} is not a per-command option (the sweep runs the "
                      "built-in GFL model with --json)",
                      name));
    bool taken = false;
    for (std::size_t k = 0; k < what.size(); ++k)
      if (apps[k].get_subcommand(what[k])->get_option_no_throw(name) != nullptr) {
        commands[k].options.insert(commands[k].options.end(), extras.begin() + i,
                                   extras.begin() + end);
        taken = true;
      }
    if (!taken)
      throw Error(
          fmt::format("sweep: option {} belongs to none of --what {}", name, fmt::join(what, ",")));
    i = end;
  }
  return commands;
}

// Each point's --set texts: KEY=VALUE with the value's shortest round-trip decimal.
std::vector<std::string> point_sets(const SweepPoints& points, std::size_t i) {
  std::vector<std::string> sets;
  for (std::size_t k = 0; k < points.keys.size(); ++k)
    sets.push_back(fmt::format("{}={}", points.keys[k], points.values[i][k]));
  return sets;
}

nlohmann::json point_object(const SweepPoints& points, std::size_t i) {
  nlohmann::json point = nlohmann::json::object();
  for (std::size_t k = 0; k < points.keys.size(); ++k) point[points.keys[k]] = points.values[i][k];
  return point;
}

// The record of point i (sweep_record): each command's --json object, or the error of the
// command that failed.
std::string point_record(const SweepCommand& cmd, const std::vector<PointCommand>& commands,
                         const SweepPoints& points, std::size_t i) {
  std::vector<std::pair<std::string, std::string>> results;
  for (const PointCommand& command : commands) {
    std::vector<nlohmann::json> printed;
    std::string error;
    try {
      JsonCapture capture([&printed](const nlohmann::json& j) { printed.push_back(j); });
      parse_command(point_commands().at(command.name),
                    command_arguments(cmd, command, point_sets(points, i)), true);
    } catch (const ExitCode&) {
      // `certify --require-certified` on an uncertified point: its JSON (certified: false) is
      // the record; the exit code is the single command's, not the sweep's.
    } catch (const lyapkit::Error& e) {
      error = e.what();
    } catch (const CLI::ParseError& e) {
      error = fmt::format("{}: {}", command.name, e.what());
    } catch (const std::exception& e) {
      error = fmt::format("{}: unexpected error: {}", command.name, e.what());
    }
    if (!error.empty()) return sweep_error_record(points, i, command.name, error);
    LYAPKIT_ASSERT(printed.size() == 1);
    results.emplace_back(
        command.name,
        printed.front().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
  return sweep_record(points, i, results);
}

// "K/N" of --shard.
std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw Error(fmt::format("sweep: --shard: expected K/N, got '{}'", text));
  return {parse_integer(text.substr(0, slash), "sweep: --shard K"),
          parse_integer(text.substr(slash + 1), "sweep: --shard N")};
}

// Progress and ETA on stderr: rewritten in place on a terminal, a line every 10 s otherwise.
class Progress {
 public:
  Progress(bool on, std::size_t total) : on_(on), total_(total), tty_(::isatty(2) != 0) {}
  void update(std::size_t done, std::size_t errors, bool final = false) {
    if (!on_) return;
    const double t = seconds();
    if (!final && t - last_ < (tty_ ? 0.2 : 10.0)) return;
    last_ = t;
    const double rate = done / std::max(t, 1e-9);
    const double eta = rate > 0 ? (total_ - done) / rate : 0;
    std::cerr << fmt::format(
                     "{}sweep: {}/{} points ({:.1f} %), {} errors, {:.1f} points/s, {} {:.0f} s",
                     tty_ ? "\r" : "", done, total_, total_ ? 100.0 * done / total_ : 100.0, errors,
                     rate, final ? "elapsed" : "ETA", final ? t : eta)
              << (tty_ && !final ? "" : "\n") << std::flush;
  }

 private:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool on_;
  std::size_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double last_ = -1e9;
};

// Opens `path` for appending (created 0644) and takes an exclusive lock (flock) on it, so that
// a second sweep on the same file is refused at once rather than doubling its points.
int open_locked(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0)
    throw Error(fmt::format("sweep: --out {}: cannot open: {}", path, std::strerror(errno)));
  const auto refuse = [&](const std::string& why) {
    ::close(fd);
    throw Error(fmt::format("sweep: --out {}: {}", path, why));
  };
  const std::string locked =
      "another sweep is writing it (the file is locked); wait for it to end or give another "
      "--out";
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
    refuse(errno == EWOULDBLOCK ? locked : std::string("cannot lock: ") + std::strerror(errno));
  // Locked, but maybe an old inode: another sweep's resume replaces the file (to drop records)
  // and locks the new one.
  struct stat opened {};
  struct stat named {};
  if (::fstat(fd, &opened) != 0 || ::stat(path.c_str(), &named) != 0 ||
      opened.st_dev != named.st_dev || opened.st_ino != named.st_ino)
    refuse(locked);
  return fd;
}

// Why `record` is not one of this sweep's: its point is not the point at its index (keys and
// values), its index is not in the shard, or its results are not those of `what`. Empty when
// it is one. (The per-command options and --set are not in a record, so they are not checked.)
std::string foreign_record(const nlohmann::json& record, const SweepPoints& points, int k, int n,
                           const std::vector<std::string>& what) {
  const auto i = record["index"].get<std::size_t>();
  if (i >= points.values.size())
    return fmt::format("its index {} is past this sweep's {} points", i, points.values.size());
  const nlohmann::json want = point_object(points, i);
  if (record["point"] != want)
    return fmt::format("its point {} is not this sweep's point {}, {}", record["point"].dump(), i,
                       want.dump());
  if (i % static_cast<std::size_t>(n) != static_cast<std::size_t>(k))
    return fmt::format("its index {} is not in --shard {}/{}", i, k, n);
  const std::set<std::string> commands(what.begin(), what.end());
  if (record["status"] == "error") {
    if (!record.contains("command") || !record["command"].is_string() ||
        !commands.count(record["command"].get<std::string>()))
      return fmt::format("it is an error of {}, not of --what {}",
                         record.value("command", nlohmann::json()).dump(), fmt::join(what, ","));
    return "";
  }
  if (record["status"] != "ok")
    return fmt::format("its status {} is neither \"ok\" nor \"error\"", record["status"].dump());
  std::set<std::string> results;
  for (const auto& [key, value] : record.items())
    if (key != "point" && key != "index" && key != "status") results.insert(key);
  if (results != commands)
    return fmt::format("it holds the results of {}, not of --what {}", fmt::join(results, ","),
                       fmt::join(what, ","));
  return "";
}

// With --resume: every record already in `path` (open and locked as `fd`) must be one of this
// sweep's (foreign_record) or the file is refused, untouched, naming the line; the points of its
// records go to `done`, and a truncated last line and records of a point already seen are
// dropped (the file rewritten and locked again). Returns the descriptor to append to.
int resume_output(const std::string& path, int fd, const SweepPoints& points, int k, int n,
                  const std::vector<std::string>& what, std::set<std::size_t>& done) {
  const SweepFile file = read_sweep_file(path, "sweep: --out");
  std::string kept;
  std::size_t repeated = 0, first_repeat = 0;
  for (std::size_t r = 0; r < file.records.size(); ++r) {
    const std::string why = foreign_record(file.records[r], points, k, n, what);
    if (!why.empty())
      throw Error(fmt::format(
          "sweep: --out {} line {}: not a record of this sweep: {} (resume with the sweep's "
          "own points, --shard and --what, or give another --out)",
          path, r + 1, why));
    if (done.insert(file.records[r]["index"].get<std::size_t>()).second) {
      kept += file.lines[r] + "\n";
    } else if (repeated++ == 0) {
      first_repeat = r + 1;
    }
  }
  if (repeated > 0)
    std::cerr << fmt::format(
        "sweep: --out {}: dropped {} record(s) of a point already there (the first at line "
        "{})\n",
        path, repeated, first_repeat);
  // Each kept line with its newline: the file's own length means nothing is dropped.
  if (kept.size() == file.bytes) return fd;
  write_file_atomically(path, kept, "sweep: --out");
  const int replaced = open_locked(path);
  ::close(fd);
  return replaced;
}

// Opens --out for appending, locked (open_locked); stdout without --out, and a FIFO or device
// as it is. Without --resume a non-empty file is refused; with it, resume_output.
int open_output(const SweepCommand& cmd, const SweepPoints& points, int k, int n,
                const std::vector<std::string>& what, std::set<std::size_t>& done) {
  if (!cmd.out) {
    if (cmd.resume) throw Error("sweep: --resume needs --out FILE (the file to complete)");
    return 1;
  }
  const std::string& path = *cmd.out;
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    if (cmd.resume)
      throw Error(
          fmt::format("sweep: --out {} is not a regular file: --resume completes a file", path));
    const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);  // /dev/stdout, a FIFO
    if (fd < 0)
      throw Error(fmt::format("sweep: --out {}: cannot open: {}", path, std::strerror(errno)));
    return fd;
  }
  const int fd = open_locked(path);
  if (cmd.resume) {
    try {
      return resume_output(path, fd, points, k, n, what, done);
    } catch (...) {
      ::close(fd);
      throw;
    }
  }
  struct stat opened {};
  if (::fstat(fd, &opened) == 0 && opened.st_size > 0) {
    ::close(fd);
    throw Error(
        fmt::format("sweep: --out {} already holds records; pass --resume to complete "
                    "it, or remove it",
                    path));
  }
  return fd;
}

// The commands of --what, in order; throws Error for an unknown or repeated one.
std::vector<std::string> parse_what(const std::string& text) {
  std::vector<std::string> what;
  for (const std::string& name : split_items(text, "sweep: --what", ',')) {
    if (!point_commands().count(name))
      throw Error(
          fmt::format("sweep: --what: unknown command '{}' (commands: {})", name, command_names()));
    if (std::find(what.begin(), what.end(), name) != what.end())
      throw Error(fmt::format("sweep: --what: {} is given twice", name));
    what.push_back(name);
  }
  return what;
}

void run(const SweepCommand& cmd, const std::vector<std::string>& extras) {
  if (!cmd.grids.empty() && cmd.points_file)
    throw Error("sweep: give --grid or --points, not both");
  if (cmd.grids.empty() && !cmd.points_file)
    throw Error("sweep: no points (give --grid KEY=START:STOP:STEP or --points FILE.csv)");
  if (cmd.threads < 1)
    throw Error(fmt::format("sweep: --threads must be >= 1, got {}", cmd.threads));
  const std::vector<std::string> what = parse_what(cmd.what);
  std::vector<SweepAxis> axes;
  for (const std::string& g : cmd.grids) axes.push_back(parse_sweep_axis(g));
  const SweepPoints points =
      cmd.points_file ? read_sweep_points_csv(*cmd.points_file) : sweep_grid(axes);
  const auto [k, n] = cmd.shard ? parse_shard(*cmd.shard) : std::pair<int, int>{0, 1};
  const std::vector<std::size_t> shard = shard_indices(points.values.size(), k, n);
  const std::vector<PointCommand> commands = point_commands_of(what, extras);
  // Options every point shares are checked once, before any point runs.
  for (const PointCommand& command : commands) {
    try {
      parse_command(point_commands().at(command.name),
                    command_arguments(cmd, command, point_sets(points, 0)), false);
    } catch (const CLI::ParseError& e) {
      throw Error(fmt::format("sweep: {} options: {}", command.name, e.what()));
    } catch (const lyapkit::Error& e) {
      throw Error(fmt::format("sweep: {} options: {}", command.name, e.what()));
    }
  }

  std::set<std::size_t> done;
  const int fd = open_output(cmd, points, k, n, what, done);
  std::vector<std::size_t> todo;
  for (std::size_t i : shard)
    if (!done.count(i)) todo.push_back(i);

  Progress progress(cmd.progress, todo.size());
  std::size_t written = 0, errors = 0;
  const auto write_line = [&](const std::string& line) {
    if (!write_all(fd, line + "\n"))
      throw Error(fmt::format("sweep: cannot write {}: {}", cmd.out.value_or("stdout"),
                              std::strerror(errno)));
    ++written;
    // The record's own status is the first one in its line (after `point` and `index`).
    const std::string error_status = "\"status\":\"error\"";
    if (line.compare(line.find("\"status\":"), error_status.size(), error_status) == 0) ++errors;
    progress.update(written, errors);
  };
  run_in_processes(
      todo.size(),
      std::min<int>(cmd.threads, static_cast<int>(std::max<std::size_t>(1, todo.size()))),
      [&](std::size_t j) { return point_record(cmd, commands, points, todo[j]); }, write_line);
  progress.update(written, errors, true);
  if (fd != 1) ::close(fd);
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto* command = app.add_subcommand(
      "sweep",
      "Run cct/zubov/ablm/atrm/sd over parameter points; one JSON line per point (SPEC §9). "
      "Options of those commands (e.g. --degree 12) are passed to each --what command that "
      "has them");
  auto cmd = std::make_shared<SweepCommand>();
  command->add_option("--config", cmd->config, "TOML file of system parameters for every point");
  command->add_option("--set", cmd->sets, "KEY=VALUE for every point (repeatable)");
  command->add_option("--grid", cmd->grids,
                      "KEY=START:STOP:STEP (STOP included; repeatable: Cartesian product, first "
                      "axis slowest)");
  command->add_option("--points", cmd->points_file,
                      "CSV file: a header row of keys, a row per point");
  command
      ->add_option("--what", cmd->what, "Commands per point, comma-separated: " + command_names())
      ->default_str("cct");
  command->add_option("--out", cmd->out, "JSON Lines output file (default: stdout)");
  add_integer_option(*command, "--threads", cmd->threads, "Worker processes (default: all cores)");
  command->add_option("--shard", cmd->shard, "K/N: only the points with index i mod N = K");
  command->add_flag("--resume", cmd->resume,
                    "Keep the complete records in --out and compute only the missing points");
  command->add_flag("--progress", cmd->progress, "Progress and ETA on stderr");
  command->allow_extras();
  command->callback([cmd, command] { run(*cmd, command->remaining()); });
}

}  // namespace lyapkit::cli
