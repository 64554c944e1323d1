// Writing an output file so that a failure (full disk, no permission) never leaves a truncated
// or empty file in place of a good one.
#pragma once

#include <string>

namespace lyapkit {

// Writes `content` to `path`. A regular file (or a new one) is written to a temporary file in
// the same folder, flushed and renamed into place, so `path` holds either its old content or
// all of the new. A path that exists and is not a regular file (/dev/stdout, a FIFO) is
// written directly. Throws Error("WHAT: cannot write PATH: REASON") on any failure, after
// removing the temporary file; `what` names the input ("--out", "--csv", "--trace").
void write_file_atomically(const std::string& path, const std::string& content,
                           const std::string& what);

}  // namespace lyapkit
