#include "apps/explorer/isolated_run.h"

#include <fmt/format.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <string>

#include "apps/cli/worker_pool.h"
#include "lib/atomic_file.h"
#include "lib/error.h"

namespace lyapkit::explorer {

namespace {

// The child's answer on the pipe: one JSON object.
std::string encode(const Response& r) {
  return nlohmann::json{{"status", r.status},
                        {"content_type", r.content_type},
                        {"body", r.body},
                        {"filename", r.filename}}
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

Response decode(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  return {j["status"].get<int>(), j["content_type"].get<std::string>(),
          j["body"].get<std::string>(), j["filename"].get<std::string>()};
}

// The child's side: the answer of `work` (an error as its error_response) on the pipe `fd`.
int child_main(int fd, const std::function<Response()>& work) {
  Response r;
  try {
    r = work();
  } catch (const ApiError& e) {
    r = error_response(e);
  } catch (const std::exception& e) {
    r = error_response({500, fmt::format("unexpected error: {}", e.what())});
  }
  return write_all(fd, encode(r)) ? 0 : 1;
}

}  // namespace

Response run_isolated(const std::function<Response()>& work, double budget_seconds) {
  cli::Child child;
  try {
    child = cli::fork_child([&work](int fd) { return child_main(fd, work); }, "serve");
  } catch (const Error& e) {
    throw ApiError{500, e.what()};
  }
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(budget_seconds));
  std::string text;
  char buffer[65536];
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      ::close(child.fd);
      cli::wait_child(child.pid, true);
      throw ApiError{503, fmt::format("the computation is over its time budget of {:g} s and was "
                                      "stopped; ask for less (a lower degree, fewer rays or "
                                      "expansions)",
                                      budget_seconds)};
    }
    pollfd p{child.fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t n = ::read(child.fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child closed its end: done (or dead)
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(child.fd);
  const int status = cli::wait_child(child.pid);
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0) || text.empty())
    throw ApiError{500, WIFSIGNALED(status)
                            ? fmt::format("the computation crashed (signal {}); the server "
                                          "is still running",
                                          WTERMSIG(status))
                            : "the computation ended without an answer"};
  return decode(text);
}

}  // namespace lyapkit::explorer
