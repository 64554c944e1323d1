// The swing kernel of classify (solvers/flow/classify.h) for one stage of the built-in GFL model
// (eq. (3)) on the fixed-size integrator, with the box capture; the TRM tracer
// (solvers/domain/trm.cpp) calls it on its StageModel directly.
#pragma once

#include "lib/gfl/model.h"
#include "solvers/flow/classify.h"

namespace lyapkit::internal {

// classify of `stage` with SEP (sep_delta, 0) from x0 (absolute δ in rad, ω in rad/s). Throws
// Error for invalid options (validate) or a non-finite sep_delta or x0.
Outcome classify_swing(const StageModel& stage, double sep_delta, const Vec2& x0,
                       const ClassifyOptions& options);

}  // namespace lyapkit::internal
