// The project's one exception type for bad user input, the one of a computation its caller
// stopped, and the "this is a bug" assert.
#pragma once

#include <stdexcept>
#include <string>

namespace lyapkit {

// Bad user input or an impossible request. The message names the input and the function
// ("model: Ki must be > 0, got -1"); the CLI prints it as one stderr line and exits non-zero.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A long computation stopped because its caller asked it to (an options struct's should_stop:
// Ctrl-C in Python). Not an error of the input; there is no result.
class Cancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Prints the failed invariant and aborts; only LYAPKIT_ASSERT calls it.
[[noreturn]] void internal_bug(const char* expr, const char* file, int line);

}  // namespace lyapkit

// An internal invariant; failing it is a bug in lyapkit, never a user error.
#define LYAPKIT_ASSERT(expr) \
  ((expr) ? static_cast<void>(0) : ::lyapkit::internal_bug(#expr, __FILE__, __LINE__))
