// Zubov's Lyapunov function for the post-fault stage, as every consumer builds it (`zubov`,
// `codegen --method zubov`, the reset trigger of `simulate`): Taylor system about the SEP,
// V^(M) (SPEC §4, eq. (9)-(12)) and its critical level c. One source of truth.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "lib/model.h"
#include "solvers/critical_level.h"
#include "symbolic/zubov.h"

namespace lyapkit {

struct ZubovLyapunovOptions {
  int degree = 16;
  std::array<double, 3> phi = {1.0, 0.0, 0.05};
  std::vector<Polynomial2::Term> phi_higher;  // further φ terms c·x1^i x2^j, i + j ≥ 3
  Arithmetic arithmetic = Arithmetic::kExact;
  ZubovForm form = ZubovForm::kV;
  int rays = 720;  // of the critical-level search
};

struct ZubovLyapunov {
  ZubovResult zu;
  CriticalLevelResult level;
};

// Throws Error prefixed by `where` ("zubov", "codegen") for a degree out of range; the
// library's own errors otherwise. `progress` (if set) is told when V is built.
ZubovLyapunov build_zubov_lyapunov(const GflModel& model, const ZubovLyapunovOptions& options,
                                   const char* where,
                                   const std::function<void(const std::string&)>& progress = {});

}  // namespace lyapkit
