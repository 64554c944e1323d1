// Zubov's Lyapunov function for the post-fault stage, as every consumer builds it (`zubov`,
// `codegen --method zubov`, the reset trigger of `simulate`): Taylor system about the SEP,
// V^(M) (SPEC §4, eq. (9)-(12)) and its critical level c. One source of truth.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "solvers/emit/evaluator_codegen.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/zubov_verdict.h"
#include "symbolic/zubov.h"

namespace lyapkit {

struct ZubovLyapunovOptions {
  int degree = 16;
  std::array<double, 3> phi = {1.0, 0.0, 0.05};
  std::vector<PolynomialN::Term> phi_higher;  // further φ terms c·x1^i x2^j, i + j ≥ 3
  Arithmetic arithmetic = Arithmetic::kExact;
  ZubovForm form = ZubovForm::kV;
  int rays = 720;  // of the critical-level search, kMinLevelRays..kMaxLevelRays

  // Throws Error prefixed by `where` ("zubov", "codegen") for a degree or ray count out of
  // range (φ is checked by zubov()).
  void validate(const char* where) const;
};

struct ZubovLyapunov {
  ZubovResult zu;
  CriticalLevelResult level;
};

// Validates the options, then throws Error prefixed by `where` for a level that is not
// finite, and zubov()'s errors (bad φ, V^(M) overflowing). `progress` (if set) is told when V is
// built.
ZubovLyapunov build_zubov_lyapunov(const GflModel& model, const ZubovLyapunovOptions& options,
                                   const char* where,
                                   const std::function<void(const std::string&)>& progress = {});

// The evaluator header's spec (solvers/emit/evaluator_codegen.h, SPEC §7) of the built-in model's
// `build` made with `options`: V, its sampled level (verified_level), δ_s, the banner inputs (φ,
// arithmetic, level status, rays, R_f) and the model parameters; no certified region yet
// (solvers/certify/certified_evaluator.h adds it). Name "lyapkit_v" until the caller sets
// spec.name. Throws Error as verified_level.
EvaluatorSpec zubov_evaluator_spec(const GflModel& model, const ZubovLyapunov& build,
                                   const ZubovLyapunovOptions& options);

// The degrees first, first + step, ... up to last of a sweep (`zubov --degrees A:B:S`).
// Throws Error("WHERE: degrees ...") unless kMinZubovDegree <= first <= last <=
// kMaxZubovDegree and step >= 1.
std::vector<int> zubov_degree_sweep(int first, int last, int step, const char* where);

}  // namespace lyapkit
