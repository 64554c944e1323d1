// Writing an output file so that a failure (full disk, no permission) never leaves a truncated
// or empty file in place of a good one.
#pragma once

#include <string>

namespace lyapkit {

// Writes all of `content` to file descriptor `fd` (retrying short writes and EINTR); false when
// it cannot (the reader of a pipe has gone: EPIPE, a full disk, ...), with errno set.
bool write_all(int fd, const std::string& content);

// Writes `content` to `path`. A regular file (or a new one) is written to a temporary file in
// the same folder, flushed and renamed into place, so it holds either its old content or all
// of the new; a symlink is written through (its final target is replaced, the link kept). A
// path that is not a regular file (/dev/stdout, /dev/fd/N, a FIFO, a device), or a link to
// one, is written directly. Throws Error("WHAT: cannot write PATH: REASON") on any failure,
// after removing the temporary file; `what` names the input ("codegen --out", "--trace").
void write_file_atomically(const std::string& path, const std::string& content,
                           const std::string& what);

// Whether `path` names the file this process's stdout writes to (/dev/stdout, /dev/fd/1, or
// the file stdout is redirected to): a command printing --json must not also write there.
bool names_stdout(const std::string& path);

}  // namespace lyapkit
