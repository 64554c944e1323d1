// The level search of certify() (issue 11, item 2), shared by the 2-state and the n-state
// provers. Internal to solvers/.
#pragma once

#include <functional>

#include "solvers/certify.h"

namespace lyapkit::internal {

// From `level` (whose proof holds when `certified`) brackets the largest certified level and
// bisects the bracket to options.tolerance: upward to (1 + max_raise)·level when it holds,
// halving down to 1e-3·level when it does not. attempt(c) proves c and returns whether it
// holds; reach() is the level up to which the last certified proof (or the one at `level`) also
// holds (its own level when nothing is known beyond it), tried at once below the bracket's top.
void search_level(double level, bool certified, const CertifyOptions& options,
                  const std::function<bool(double)>& attempt, const std::function<double()>& reach);

}  // namespace lyapkit::internal
