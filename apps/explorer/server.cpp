#include "apps/explorer/server.h"

#include <fmt/format.h>
#include <httplib.h>

#include <csignal>
#include <filesystem>
#include <iostream>
#include <mutex>

#include "apps/explorer/connection_gate.h"
#include "apps/explorer/isolated_run.h"
#include "apps/explorer/request_guard.h"
#include "apps/explorer/response_cache.h"
#include "lib/error.h"
#include "lib/private_folder.h"

namespace lyapkit::explorer {

namespace {

// The computation's private folder (lib/private_folder.h); a failure is the server's (500).
PrivateFolder private_folder() {
  try {
    return PrivateFolder("lyapkit-serve", "serve");
  } catch (const Error& e) {
    throw ApiError{500, e.what()};
  }
}

namespace fs = std::filesystem;

// Every answer's: no content sniffing, and for the page only its own scripts, styles, images
// and API (no inline script or style, no frames, no forms).
const httplib::Headers kSecurityHeaders = {
    {"X-Content-Type-Options", "nosniff"},
    {"Content-Security-Policy",
     "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
     "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"}};

// The query of `target` ("/api/x?a=1&set=Xc=0.3") in order, each item split at its first '='
// (httplib's own parse splits `set=Xc=0.3` at the last one) and URL-decoded.
QueryParams query_params(const std::string& target) {
  QueryParams params;
  const std::size_t q = target.find('?');
  if (q == std::string::npos) return params;
  std::size_t begin = q + 1;
  while (begin <= target.size()) {
    std::size_t end = target.find('&', begin);
    if (end == std::string::npos) end = target.size();
    const std::string item = target.substr(begin, end - begin);
    if (!item.empty()) {
      const std::size_t eq = item.find('=');
      params.emplace_back(httplib::detail::decode_url(item.substr(0, eq), true),
                          eq == std::string::npos
                              ? std::string()
                              : httplib::detail::decode_url(item.substr(eq + 1), true));
    }
    begin = end + 1;
  }
  return params;
}

void send(httplib::Response& res, const Response& r, const char* cache) {
  res.status = r.status;
  res.set_content(r.body, r.content_type.c_str());
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Lyapkit-Cache", cache);
  if (!r.filename.empty())
    res.set_header("Content-Disposition", fmt::format("attachment; filename=\"{}\"", r.filename));
}

// The API's handler: canonical request, cache, else one computation at a time.
class Api {
 public:
  // `models_folder`: the canonical folder of serve --models, or empty.
  Api(const ServerOptions& options, const CommandRunner& run, fs::path models_folder)
      : options_(options),
        run_(run),
        models_folder_(std::move(models_folder)),
        cache_(static_cast<std::size_t>(options.cache_mb * 1e6)) {}

  void handle(const httplib::Request& req, httplib::Response& res) {
    try {
      const CanonicalRequest request =
          canonical_request(req.matches[1], query_params(req.target), models_folder_);
      const std::string key = request.key();
      if (auto hit = cache_.find(key)) return send(res, *hit, "hit");
      std::lock_guard<std::mutex> lock(compute_mutex_);
      if (auto hit = cache_.find(key)) return send(res, *hit, "hit");  // computed meanwhile
      // Removed after the child, whether it answered, failed or was killed.
      const PrivateFolder scratch = private_folder();
      const Response r = run_isolated([&] { return compute(request, run_, scratch.path()); },
                                      options_.budget_seconds);
      record_answer(request, r);
      if (r.status == 200 || r.status == 400) cache_.store(key, r);  // deterministic answers
      send(res, r, "miss");
    } catch (const ApiError& e) {
      send(res, error_response(e), "none");
    }
  }

 private:
  const ServerOptions& options_;
  const CommandRunner& run_;
  const fs::path models_folder_;
  ResponseCache cache_;
  std::mutex compute_mutex_;
};

}  // namespace

void ServerOptions::validate(const char* where) const {
  if (host.empty()) throw Error(fmt::format("{}: host must not be empty", where));
  if (!is_local_host(host) && !allow_remote)
    throw Error(fmt::format(
        "{}: host {} is not local; the explorer runs computations for anyone who can reach "
        "it, so a non-local host needs allow_remote (--allow-remote)",
        where, host));
  if (port < 0 || port > 65535)
    throw Error(fmt::format("{}: port must be in [0, 65535], got {}", where, port));
  if (!(budget_seconds > 0 && budget_seconds <= 3600))
    throw Error(
        fmt::format("{}: budget_seconds must be in (0, 3600] s, got {:g}", where, budget_seconds));
  if (threads < 1 || threads > 256)
    throw Error(fmt::format("{}: threads must be in [1, 256], got {}", where, threads));
  if (!(cache_mb > 0 && cache_mb <= 65536))
    throw Error(fmt::format("{}: cache_mb must be in (0, 65536] MB, got {:g}", where, cache_mb));
  if (!models_dir.empty() && !fs::is_directory(models_dir))
    throw Error(fmt::format("{}: models_dir {} is not a folder", where, models_dir));
  for (const char* sub : {"static", "vendor"})
    if (!fs::is_directory(fs::path(page_dir) / sub))
      throw Error(fmt::format("{}: page_dir {} has no {}/ folder", where, page_dir, sub));
}

void serve(const ServerOptions& options, const CommandRunner& run) {
  options.validate("serve");
  std::signal(SIGPIPE, SIG_IGN);  // a client (or stdout's reader) gone is not the server's end
  httplib::Server server;
  int port = options.port;  // the bound one, below, before any connection is taken
  const std::size_t threads = static_cast<std::size_t>(options.threads);
  server.new_task_queue = [threads, &port] { return new GatedThreadPool(threads, port); };
  // One request per connection: each passes the gate, and a refused request's body, never
  // read, ends with its connection instead of being read as the next request.
  server.set_keep_alive_max_count(1);
  server.set_tcp_nodelay(true);  // answers of tens of kB: no Nagle stalls against delayed ACKs
  server.set_default_headers(kSecurityHeaders);
  server.set_pre_routing_handler(
      [&port, &options](const httplib::Request& req, httplib::Response& res) {
        const std::optional<ApiError> refused = refusal(req, port, options.allow_remote);
        if (!refused) return httplib::Server::HandlerResponse::Unhandled;
        send(res, error_response(*refused), "none");
        if (refused->status == 405) res.set_header("Allow", "GET, HEAD");
        return httplib::Server::HandlerResponse::Handled;
      });
  Api api(options, run,
          options.models_dir.empty() ? fs::path() : fs::canonical(options.models_dir));
  server.Get(R"(/api/([a-z]+))",
             [&api](const httplib::Request& req, httplib::Response& res) { api.handle(req, res); });
  // Uncompressed, as the API's answers (see Response::content_type).
  server.set_file_extension_and_mimetype_mapping("js", "application/javascript; charset=utf-8");
  server.set_mount_point("/", (fs::path(options.page_dir) / "static").string());
  server.set_mount_point("/vendor", (fs::path(options.page_dir) / "vendor").string());
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        std::string message = "unexpected error";
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          message += std::string(": ") + e.what();
        } catch (...) {
        }
        send(res, error_response({500, message}), "none");
      });
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.body.empty())
      send(res,
           error_response(
               {res.status, fmt::format("{} {}: HTTP {}", req.method, req.path, res.status)}),
           "none");
  });
  if (port == 0)
    port = server.bind_to_any_port(options.host);
  else if (!server.bind_to_port(options.host, port))
    port = -1;
  if (port < 0)
    throw Error(fmt::format("serve: cannot listen on {}:{} (in use, or not an address here)",
                            options.host, options.port));
  const bool v6 = options.host.find(':') != std::string::npos;
  std::cout << fmt::format("lyapkit serve: http://{}{}{}:{}/", v6 ? "[" : "", options.host,
                           v6 ? "]" : "", port)
            << std::endl;
  if (!server.listen_after_bind())
    throw Error(fmt::format("serve: the server on {}:{} stopped", options.host, port));
}

}  // namespace lyapkit::explorer
