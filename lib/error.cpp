#include "lib/error.h"

#include <cstdio>
#include <cstdlib>

namespace lyapkit {

void internal_bug(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "lyapkit: internal error (this is a bug): %s at %s:%d\n", expr, file, line);
  std::abort();
}

}  // namespace lyapkit
