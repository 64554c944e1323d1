// Work in forked processes: GiNaC and CLN keep global reference counts and are not
// thread-safe, so `lyapkit sweep --threads N` runs N worker processes, not threads, and the
// explorer runs each computation in a child it can kill (apps/explorer/isolated_run.h).
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace lyapkit::cli {

// A forked child and the read end of the pipe it writes to.
struct Child {
  pid_t pid = -1;
  int fd = -1;
};

// Forks a child that runs body(fd), fd the write end of a new pipe, and exits with body's
// status (std::_Exit: no atexit handlers, no flushing of the parent's copied buffers); it dies
// with this process (PR_SET_PDEATHSIG). `close_in_child` are descriptors the child closes
// first. Throws Error("WHERE: pipe: ...") or ("WHERE: fork: ...").
Child fork_child(const std::function<int(int fd)>& body, const char* where,
                 const std::vector<int>& close_in_child = {});

// The status of child `pid` (waitpid, retrying EINTR); with `kill`, killed first.
int wait_child(pid_t pid, bool kill = false);

// Runs produce(j) for every j < count and hands each result line (no newline in it) to
// consume, in this process, as the lines arrive. With workers > 1, worker w is a forked child
// computing j = w, w + workers, ... and writing each line to its pipe as soon as it is done;
// lines then arrive in completion order. With workers = 1 everything runs here, in order of j.
// Throws Error("sweep: worker process W ...") after the other workers finish when a worker
// ends abnormally (killed, crashed), its remaining items undone.
void run_in_processes(std::size_t count, int workers,
                      const std::function<std::string(std::size_t)>& produce,
                      const std::function<void(const std::string&)>& consume);

}  // namespace lyapkit::cli
