// `lyapkit serve [--port 8080] [--host 127.0.0.1] [--allow-remote] [--budget S] [--threads N]
// [--cache-mb MB] [--models DIR]`: the interactive explorer (apps/explorer/server.h): the page
// and the JSON API whose answers are the --json objects of model, models, sd, zubov, ablm, atrm,
// simulate and codegen, each run through its own command code here.
#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "apps/cli/common.h"
#include "apps/explorer/server.h"
#include "lib/error.h"

#ifndef LYAPKIT_EXPLORER_DIR
#error "LYAPKIT_EXPLORER_DIR (the source tree's apps/explorer/) must be defined by the build"
#endif

namespace lyapkit::cli {

namespace {

// The commands of the API (explorer::api_commands()) by name.
const std::map<std::string, void (*)(CLI::App&)>& serve_commands() {
  static const std::map<std::string, void (*)(CLI::App&)> table = {
      {"model", register_model},       {"models", register_models},  {"sd", register_sd},
      {"zubov", register_zubov},       {"ablm", register_ablm},      {"atrm", register_atrm},
      {"simulate", register_simulate}, {"codegen", register_codegen}};
  return table;
}

// `lyapkit ARGS...` in this process: the command's --json object (explorer::CommandRunner).
nlohmann::json run_command(const std::vector<std::string>& args) {
  std::vector<nlohmann::json> printed;
  try {
    JsonCapture capture([&printed](const nlohmann::json& j) { printed.push_back(j); });
    parse_command(serve_commands().at(args.front()), args, true);
  } catch (const CLI::ParseError& e) {
    throw Error(fmt::format("{}: {}", args.front(), e.what()));
  }
  if (printed.size() != 1)
    throw Error(fmt::format("{}: the command printed {} JSON objects, not one", args.front(),
                            printed.size()));
  return printed.front();
}

// The folder with static/ and vendor/: installed in BIN/../share/lyapkit/explorer, else the
// source tree's apps/explorer/.
std::string page_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        (exe.parent_path() / ".." / "share" / "lyapkit" / "explorer").lexically_normal();
    if (fs::is_directory(installed / "static", ec)) return installed.string();
  }
  return LYAPKIT_EXPLORER_DIR;
}

}  // namespace

void register_serve(CLI::App& app) {
  auto* command = app.add_subcommand(
      "serve", "Interactive explorer in the browser: the page and its JSON API (README Explorer)");
  auto options = std::make_shared<explorer::ServerOptions>();
  command->add_option("--host", options->host, "Address to listen on")->capture_default_str();
  add_integer_option(*command, "--port", options->port,
                     "TCP port (default 8080; 0: any free port, printed)");
  command->add_flag("--allow-remote", options->allow_remote,
                    "Allow a --host other than 127.0.0.1, localhost or ::1");
  add_number_option(*command, "--budget", options->budget_seconds,
                    "Wall-clock budget per computation, s (default 60; over it: HTTP 503)");
  add_integer_option(*command, "--threads", options->threads,
                     "HTTP worker threads (default 32; computations run one at a time)");
  add_number_option(*command, "--cache-mb", options->cache_mb,
                    "Answers kept in memory, MB (default 128; the least recently used go first)");
  command->add_option("--models", options->models_dir,
                      "Folder of model files the API may load: model=FILE.toml, relative to it");
  command->callback([options] {
    options->page_dir = page_dir();
    explorer::serve(*options, run_command);
  });
}

}  // namespace lyapkit::cli
