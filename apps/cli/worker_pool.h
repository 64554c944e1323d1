// Work spread over forked processes: GiNaC and CLN keep global reference counts and are not
// thread-safe, so `lyapkit sweep --threads N` runs N worker processes, not threads.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace lyapkit::cli {

// Runs produce(j) for every j < count and hands each result line (no newline in it) to
// consume, in this process, as the lines arrive. With workers > 1, worker w is a forked child
// computing j = w, w + workers, ... and writing each line to its pipe as soon as it is done;
// lines then arrive in completion order. With workers = 1 everything runs here, in order of j.
// Throws Error("sweep: worker process W ...") after the other workers finish when a worker
// ends abnormally (killed, crashed), its remaining items undone.
// Writes all of `text` to file descriptor `fd` (retrying short writes and EINTR); false when it
// cannot (the reader of a pipe has gone: EPIPE, a full disk, ...), with errno set.
bool write_all(int fd, const std::string& text);

void run_in_processes(std::size_t count, int workers,
                      const std::function<std::string(std::size_t)>& produce,
                      const std::function<void(const std::string&)>& consume);

}  // namespace lyapkit::cli
