// Ctrl-C during a long library call (issue 22, item 9): the call runs on a thread of its own
// with the GIL released while the calling thread runs Python's signal handlers every
// kSignalPoll (PyErr_CheckSignals). When a handler raises (KeyboardInterrupt), should_stop
// turns true: the library's loops that poll it (CertifyOptions::should_stop) stop and throw
// Cancelled, and the handler's exception is raised in Python.
#pragma once

#include <pybind11/pybind11.h>

#include <chrono>
#include <functional>

namespace lyapkit::python {

inline constexpr std::chrono::milliseconds kSignalPoll{20};

// Runs compute(should_stop) as above; rethrows what compute throws, or the signal handler's
// exception when one raised (even if compute then ended normally). Call it with the GIL held;
// compute must not touch Python objects.
void run_interruptible(
    const std::function<void(const std::function<bool()>& should_stop)>& compute);

}  // namespace lyapkit::python
