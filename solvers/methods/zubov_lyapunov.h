// Zubov's Lyapunov function for the post-fault stage of a fault scenario (the built-in GFL's,
// gfl_scenario, or a model file's, SPEC §8), as every consumer builds it (`zubov`, `codegen
// --method zubov`, the reset trigger of `simulate`, certify): Taylor data about the post-fault
// SEP, V^(M) (SPEC §4, eq. (9)-(12)) and its critical level c with the true dynamics, in
// coordinates x = state − SEP. One source of truth.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "lib/system.h"
#include "solvers/emit/evaluator_codegen.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/zubov_verdict.h"
#include "symbolic/model/model_file.h"
#include "symbolic/zubov.h"

namespace lyapkit {

struct ZubovLyapunovOptions {
  int degree = 16;  // M, kMinZubovDegree..kMaxZubovDegree
  // φ's quadratic part: the n(n+1)/2 coefficients of x_i x_j (i ≤ j) in graded order (x1²,
  // x1x2, …, x1xn, x2², …); empty: default_phi(n) (for 2 states the paper's (1, 0, 0.05)).
  std::vector<double> phi;
  std::vector<Polynomial::Term> phi_higher;  // further φ terms, total degree 3..M
  Arithmetic arithmetic = Arithmetic::kExact;
  ZubovForm form = ZubovForm::kV;
  // The critical-level search; empty: the model's own (level_search).
  std::optional<CriticalLevelOptions> level;

  // `level`, or the model's own search: CriticalLevelOptions::box_rays() for a post-fault stage
  // with a SwingForm (the built-in GFL's), metric_rays() for any other model.
  CriticalLevelOptions level_search(const FaultScenario& scenario) const;

  // Throws Error prefixed by `where` ("zubov", "codegen") for a degree out of range or bad
  // level options (build_zubov_lyapunov also refuses a φ of the wrong size for the model's n
  // states, and zubov one that is not definite).
  void validate(const char* where) const;
};

struct ZubovLyapunov {
  std::vector<double> phi;  // the quadratic φ used
  ZubovResult zu;
  CriticalLevelResult level;
  ZubovVerdict verdict(bool ecct_conservative = false) const {
    return zubov_verdict(level.c, level.verified, ecct_conservative);
  }
};

// Validates the options, then throws Error prefixed by `where` for a φ of the wrong size or a
// level that is not finite, and zubov()'s errors (bad φ, A not Hurwitz, V^(M) overflowing).
// `progress` (if set) is told when V is built. Throws Error if the post-fault stage offers no
// Taylor data (the built-in's and model files' do).
ZubovLyapunov build_zubov_lyapunov(const FaultScenario& scenario,
                                   const ZubovLyapunovOptions& options, const char* where,
                                   const std::function<void(const std::string&)>& progress = {});

// The evaluator header's spec (solvers/emit/evaluator_codegen.h, SPEC §7) of the built-in model's
// `build` made with `options`: V, its sampled level (verified_level), δ_s, the banner inputs (φ,
// arithmetic, level status, rays, R_f) and the model parameters; no certified region yet
// (solvers/certify/certified_evaluator.h adds it). Name "lyapkit_v" until the caller sets
// spec.name. Throws Error as verified_level.
EvaluatorSpec zubov_evaluator_spec(const GflModel& model, const ZubovLyapunov& build,
                                   const ZubovLyapunovOptions& options);

// The same for a model file: V, its verified level, the post-fault SEP, the model's states and
// parameters, and the banner inputs (model file, φ, arithmetic, level status and directions).
EvaluatorSpec zubov_evaluator_spec(const ModelFile& model, const ZubovLyapunov& build,
                                   const ZubovLyapunovOptions& options);

// The degrees first, first + step, ... up to last of a sweep (`zubov --degrees A:B:S`).
// Throws Error("WHERE: degrees ...") unless kMinZubovDegree <= first <= last <=
// kMaxZubovDegree and step >= 1.
std::vector<int> zubov_degree_sweep(int first, int last, int step, const char* where);

}  // namespace lyapkit
