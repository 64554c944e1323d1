// The swing kernel of classify (solvers/flow/classify.h) for a system in the swing form (eq. (3),
// System::swing_form) on the fixed-size integrator, with the box capture; the TRM tracer
// (solvers/domain/trm.cpp) calls it on a stage's swing form directly.
#pragma once

#include "lib/system.h"
#include "solvers/flow/classify.h"

namespace lyapkit::internal {

// classify of the swing form `form` with SEP (sep_delta, 0) from x0 (absolute δ in rad, ω in
// rad/s). Throws Error for invalid options (validate) or a non-finite sep_delta or x0.
Outcome classify_swing(const SwingForm& form, double sep_delta, const Vec2& x0,
                       const ClassifyOptions& options);

}  // namespace lyapkit::internal
