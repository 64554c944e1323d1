#include "apps/cli/worker_pool.h"

#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <vector>

#include "lib/error.h"

namespace lyapkit::cli {

namespace {

[[noreturn]] void worker_main(pid_t parent, int fd, std::size_t first, std::size_t count,
                              std::size_t stride,
                              const std::function<std::string(std::size_t)>& produce) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);        // a killed sweep takes its workers with it
  if (::getppid() != parent) std::_Exit(1);  // killed before prctl took effect
  int status = 0;
  try {
    for (std::size_t j = first; j < count; j += stride)
      if (!write_all(fd, produce(j) + "\n")) {
        status = 1;
        break;
      }
  } catch (const std::exception& e) {
    std::cerr << "lyapkit: sweep worker: " << e.what() << "\n";
    status = 1;
  }
  ::close(fd);
  std::_Exit(status);  // no atexit handlers, no flushing of the parent's copied buffers
}

struct Worker {
  pid_t pid = -1;
  int fd = -1;
  std::string pending;  // bytes after the last newline received
};

}  // namespace

bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

namespace {

// Forks min(workers, count) workers, worker w computing j = w, w + workers, ...
std::vector<Worker> spawn_workers(std::size_t count, std::size_t stride,
                                  const std::function<std::string(std::size_t)>& produce) {
  std::cout.flush();
  std::fflush(nullptr);
  std::vector<Worker> pool;
  const pid_t parent = ::getpid();
  for (std::size_t w = 0; w < stride && w < count; ++w) {
    int fds[2];
    if (::pipe(fds) != 0) throw Error(fmt::format("sweep: pipe: {}", std::strerror(errno)));
    const pid_t pid = ::fork();
    if (pid < 0) throw Error(fmt::format("sweep: fork: {}", std::strerror(errno)));
    if (pid == 0) {
      ::close(fds[0]);
      for (const Worker& other : pool) ::close(other.fd);
      worker_main(parent, fds[1], w, count, stride, produce);
    }
    ::close(fds[1]);
    pool.push_back({pid, fds[0], {}});
  }
  return pool;
}

// Reads one chunk from `w`, handing each complete line to consume; false at its end.
bool read_lines(Worker& w, const std::function<void(const std::string&)>& consume) {
  char buffer[65536];
  const ssize_t n = ::read(w.fd, buffer, sizeof buffer);
  if (n < 0 && errno == EINTR) return true;
  if (n <= 0) return false;
  w.pending.append(buffer, static_cast<std::size_t>(n));
  std::size_t start = 0;
  for (std::size_t nl; (nl = w.pending.find('\n', start)) != std::string::npos; start = nl + 1)
    consume(w.pending.substr(start, nl - start));
  w.pending.erase(0, start);
  return true;
}

// Hands the workers' lines to consume as they arrive, until every pipe is closed.
void drain(std::vector<Worker>& pool, const std::function<void(const std::string&)>& consume) {
  std::size_t open = pool.size();
  while (open > 0) {
    std::vector<pollfd> polls;
    for (const Worker& w : pool)
      if (w.fd >= 0) polls.push_back({w.fd, POLLIN, 0});
    if (::poll(polls.data(), polls.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("sweep: poll: {}", std::strerror(errno)));
    }
    for (const pollfd& p : polls) {
      if (p.revents == 0) continue;
      Worker& w =
          *std::find_if(pool.begin(), pool.end(), [&](const Worker& x) { return x.fd == p.fd; });
      if (read_lines(w, consume)) continue;
      ::close(w.fd);
      w.fd = -1;
      --open;
    }
  }
}

// Waits for every worker; throws Error naming those that ended abnormally.
void reap(const std::vector<Worker>& pool) {
  std::string failures;
  for (std::size_t k = 0; k < pool.size(); ++k) {
    int status = 0;
    while (::waitpid(pool[k].pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) continue;
    failures += fmt::format("{}worker process {} {}", failures.empty() ? "" : "; ", k,
                            WIFSIGNALED(status)
                                ? fmt::format("was killed by signal {}", WTERMSIG(status))
                                : fmt::format("exited with status {}", WEXITSTATUS(status)));
  }
  if (!failures.empty())
    throw Error("sweep: " + failures + "; its points are missing (run again with --resume)");
}

}  // namespace

void run_in_processes(std::size_t count, int workers,
                      const std::function<std::string(std::size_t)>& produce,
                      const std::function<void(const std::string&)>& consume) {
  LYAPKIT_ASSERT(workers >= 1);
  if (workers == 1 || count <= 1) {
    for (std::size_t j = 0; j < count; ++j) consume(produce(j));
    return;
  }
  std::vector<Worker> pool = spawn_workers(count, static_cast<std::size_t>(workers), produce);
  drain(pool, consume);
  reap(pool);
}

}  // namespace lyapkit::cli
