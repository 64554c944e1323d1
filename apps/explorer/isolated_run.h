// One computation of the explorer in a forked child process, under a wall-clock budget. GiNaC
// and CLN are not thread-safe and a command's run cannot be interrupted in-process; a child can
// be killed, and its crash is not the server's.
#pragma once

#include <functional>

#include "apps/explorer/api.h"

namespace lyapkit::explorer {

// Runs `work` in a forked child and returns its Response (an ApiError it throws comes back as
// error_response). Throws ApiError 503 when the child is still running after budget_seconds
// (it is killed), 500 when it dies without an answer (a crash) or fork/pipe fail.
Response run_isolated(const std::function<Response()>& work, double budget_seconds);

}  // namespace lyapkit::explorer
