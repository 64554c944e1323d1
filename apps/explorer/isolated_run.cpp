#include "apps/explorer/isolated_run.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "apps/cli/worker_pool.h"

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

[[noreturn]] void child_main(pid_t parent, int fd, const std::function<Response()>& work) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a stopped server takes its computation with it
  if (::getppid() != parent) std::_Exit(1);
  Response r;
  try {
    r = work();
  } catch (const ApiError& e) {
    r = error_response(e);
  } catch (const std::exception& e) {
    r = error_response({500, fmt::format("unexpected error: {}", e.what())});
  }
  const bool written = cli::write_all(fd, encode(r));
  ::close(fd);
  std::_Exit(written ? 0 : 1);  // no atexit handlers, no flushing of the server's buffers
}

// Kills and reaps the child.
void reap(pid_t pid, bool kill) {
  if (kill) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

}  // namespace

Response run_isolated(const std::function<Response()>& work, double budget_seconds) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw ApiError{500, fmt::format("serve: pipe: {}", std::strerror(errno))};
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw ApiError{500, fmt::format("serve: fork: {}", std::strerror(errno))};
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(parent, fds[1], work);
  }
  ::close(fds[1]);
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
      ::close(fds[0]);
      reap(pid, true);
      throw ApiError{503, fmt::format("the computation is over its time budget of {:g} s and was "
                                      "stopped; ask for less (a lower degree, fewer rays or "
                                      "expansions)",
                                      budget_seconds)};
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child closed its end: done (or dead)
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0) || text.empty())
    throw ApiError{500, WIFSIGNALED(status)
                            ? fmt::format("the computation crashed (signal {}); the server "
                                          "is still running",
                                          WTERMSIG(status))
                            : "the computation ended without an answer"};
  return decode(text);
}

}  // namespace lyapkit::explorer
