#include "apps/cli/worker_pool.h"

#include <fcntl.h>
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

#include "lib/atomic_file.h"
#include "lib/error.h"

namespace lyapkit::cli {

Child fork_child(const std::function<int(int fd)>& body, const char* where,
                 const std::vector<int>& close_in_child) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw Error(fmt::format("{}: pipe: {}", where, std::strerror(errno)));
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(fmt::format("{}: fork: {}", where, std::strerror(errno)));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);        // a killed parent takes its children with it
    if (::getppid() != parent) std::_Exit(1);  // killed before prctl took effect
    ::close(fds[0]);
    for (int fd : close_in_child) ::close(fd);
    const int status = body(fds[1]);
    ::close(fds[1]);
    std::_Exit(status);
  }
  ::close(fds[1]);
  return {pid, fds[0]};
}

int wait_child(pid_t pid, bool kill) {
  if (kill) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

namespace {

struct Worker : Child {
  std::string pending;  // bytes after the last newline received
};

// Forks min(workers, count) workers, worker w computing j = w, w + workers, ...
std::vector<Worker> spawn_workers(std::size_t count, std::size_t stride,
                                  const std::function<std::string(std::size_t)>& produce) {
  std::cout.flush();
  std::vector<Worker> pool;
  std::vector<int> open;  // the other workers' pipes, closed in each new one
  for (std::size_t w = 0; w < stride && w < count; ++w) {
    const auto work = [&](int fd) {
      try {
        for (std::size_t j = w; j < count; j += stride)
          if (!write_all(fd, produce(j) + "\n")) return 1;
      } catch (const std::exception& e) {
        std::cerr << "lyapkit: sweep worker: " << e.what() << "\n";
        return 1;
      }
      return 0;
    };
    pool.push_back({fork_child(work, "sweep", open), {}});
    open.push_back(pool.back().fd);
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
    const int status = wait_child(pool[k].pid);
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
