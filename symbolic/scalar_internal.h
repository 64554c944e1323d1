// The scalar operations shared by the recursions that run in both arithmetics (double and exact
// CLN rationals), e.g. Zubov's. Internal: includes CLN, so only symbolic/*.cpp may include it.
#pragma once

#include <cln/rational.h>

#include <type_traits>

#include "symbolic/rational_internal.h"
#include "symbolic/taylor_options.h"

namespace lyapkit::internal {

inline bool is_zero(double x) { return x == 0.0; }
inline bool is_zero(const cln::cl_RA& x) { return cln::zerop(x); }
inline double to_double(double x) { return x; }

// x in arithmetic S: itself, or its rational within kRationalTolerance.
template <class S>
S from_double(double x) {
  if constexpr (std::is_same_v<S, cln::cl_RA>) {
    return rationalize(x, kRationalTolerance);
  } else {
    return x;
  }
}

}  // namespace lyapkit::internal
