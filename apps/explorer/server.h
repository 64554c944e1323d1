// `lyapkit serve`: the explorer's HTTP server (issue 13, README "Explorer"). Serves the page
// (static/ and vendor/) and the JSON API of apps/explorer/api.h from a thread pool: cached
// answers, files and refusals concurrently, computations one at a time in a child process
// under a time budget (apps/explorer/isolated_run.h). What it takes and refuses (issue 22):
// apps/explorer/connection_gate.h, request_guard.h, offered_options.h and model_folder.h.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <string>

#include "apps/explorer/api.h"

namespace lyapkit::explorer {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (the one taken is printed)
  // A host other than 127.0.0.1/localhost/::1 needs it; with it any Host header is answered.
  bool allow_remote = false;
  double budget_seconds = 60;  // s per computation, in (0, 3600]
  int threads = 32;            // HTTP worker threads, 1..256
  double cache_mb = 128;       // answers kept, MB (10^6 bytes), in (0, 65536]
  std::string models_dir;      // a folder whose FILE.toml requests may name; "" for none
  std::string page_dir;        // the folder holding static/ and vendor/

  // Throws Error("WHERE: FIELD ...") naming the first bad field.
  void validate(const char* where) const;
};

// Binds, prints "lyapkit serve: http://HOST:PORT/" on stdout, then serves until the process
// ends. Throws Error for invalid options or when the address cannot be bound.
void serve(const ServerOptions& options, const CommandRunner& run);

}  // namespace lyapkit::explorer
