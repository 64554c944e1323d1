// The steps that `zubov` and `codegen --method zubov` share: Taylor system of the post-fault
// stage about the SEP, Zubov's V^(M), and its critical level c.
#pragma once

#include <array>
#include <functional>
#include <string>

#include "lib/model.h"
#include "solvers/critical_level.h"
#include "symbolic/zubov.h"

namespace lyapkit::cli {

struct ZubovBuildOptions {
  int degree = 16;
  std::array<double, 3> phi = {1.0, 0.0, 0.05};
  Arithmetic arithmetic = Arithmetic::kExact;
  ZubovForm form = ZubovForm::kV;
  int rays = 720;  // of the critical-level search
};

struct ZubovBuild {
  ZubovResult zu;
  CriticalLevelResult level;
};

// Throws Error prefixed by `where` ("zubov", "codegen") for a degree out of range; the
// library's own errors otherwise. `progress` (if set) is told when V is built.
ZubovBuild build_zubov(const GflModel& model, const ZubovBuildOptions& options, const char* where,
                       const std::function<void(const std::string&)>& progress = {});

}  // namespace lyapkit::cli
