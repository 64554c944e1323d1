// The 2-state kernel of zubov() (symbolic/zubov.h): for n = 2, L_m in the basis x1^i x2^(m−i) is
// tridiagonal, solved fraction-free over the integers (exact) or by a balanced LU (double).
// Internal: zubov() validates the options and the system before calling it.
#pragma once

#include "symbolic/zubov.h"

namespace lyapkit::internal {

// system has 2 states, options are valid for it and options.q has its 3 numbers.
ZubovResult zubov_tridiagonal(const TaylorSystem& system, const ZubovOptions& options);

}  // namespace lyapkit::internal
