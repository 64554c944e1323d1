// Zubov's Lyapunov function for the post-fault stage of a model file (SPEC §8), the n-state
// counterpart of solvers/methods/zubov_lyapunov.h: Taylor data about the post-fault SEP, V^(M) by
// zubov (SPEC §4, eq. (9)-(12)) and its critical level with the true dynamics
// (critical_level, metric rays), in coordinates x = state − SEP.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "solvers/domain/reference_domain.h"
#include "solvers/emit/evaluator_codegen.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/zubov_verdict.h"
#include "symbolic/model/model_file.h"
#include "symbolic/zubov.h"

namespace lyapkit {

struct ZubovLyapunovNOptions {
  int degree = 16;  // M, kMinZubovDegree..kMaxZubovDegree
  Arithmetic arithmetic = Arithmetic::kExact;
  ZubovForm form = ZubovForm::kV;
  // φ's quadratic part: the n(n+1)/2 coefficients of x_i x_j (i ≤ j) in graded order (x1²,
  // x1x2, …, x1xn, x2², …); empty: default_phi(n).
  std::vector<double> phi;
  std::vector<PolynomialN::Term> phi_higher;  // further φ terms, total degree 3..M
  CriticalLevelOptions level = CriticalLevelOptions::metric_rays();

  // Throws Error prefixed by `where` for a degree out of range or bad level options
  // (build_zubov_lyapunov also refuses a φ of the wrong size for the model's n states, and zubov
  // one that is not definite).
  void validate(const char* where) const;
};

struct ZubovLyapunovN {
  std::vector<double> phi;  // the quadratic φ used
  ZubovResult zu;
  CriticalLevelResult level;
  ZubovVerdict verdict(bool ecct_conservative = false) const {
    return zubov_verdict(level.c, level.verified, ecct_conservative);
  }
};

// Validates the options, then throws Error prefixed by `where` for a level that is not finite,
// and zubov()'s errors (bad φ, A not Hurwitz). `progress` (if set) is told when V is built.
ZubovLyapunovN build_zubov_lyapunov(const ModelFile& model, const ZubovLyapunovNOptions& options,
                                    const char* where,
                                    const std::function<void(const std::string&)>& progress = {});

struct ZubovAssessmentNOptions {
  EcctOptions ecct;               // eCCT and real CCT (solvers/flow/ecct.h)
  DomainSampleOptions reference;  // n > 2: the simulated reference domain (reference_domain.h)
  CriticalLevelOptions region =
      CriticalLevelOptions::metric_rays();  // n = 2: the rays of the region's area (sublevel_area)
};

// What a Zubov estimate of a model file is worth: eCCT against the real CCT (with a [fault]
// stage and a verified level), its coverage of the reference domain, and the verdicts
// (ZubovVerdict; conservative needs the eCCT). The reference is, for 2 states, the exact domain
// by trajectory reversing (solvers/domain/trm.h, default box): coverage is the region's share of
// its area (solvers/domain/coverage.h); for n > 2 states, the simulated sample: coverage is the
// share of its settled points inside the region.
struct ZubovAssessmentN {
  std::optional<EcctResult> ecct;  // empty: no [fault] stage, or no verified level
  Coverage coverage;  // of the region {V ≤ c} (star-shaped part about the SEP, not wrapped)
  std::string reference_method;  // how the reference was made, for reports
  std::optional<double> area;    // n = 2: the region's area (product of the states' units)
  ExactArea exact;               // n = 2: the exact domain's area, or why there is none
  DomainSample reference;        // n > 2: the sample the coverage is of (empty for n = 2)
  ZubovVerdict verdict;
};

// The eCCT is of `ecct_region` (solvers/flow/ecct.h): empty, the sampled region of V at the
// level (sampled_ecct_region with options.region.radius). Throws Error as
// sample_reference_domain, sublevel_area and ecct (solvers/flow/ecct.h) do for invalid options.
ZubovAssessmentN assess_zubov(const ModelFile& model, const ZubovLyapunovN& build,
                              const ZubovAssessmentNOptions& options = {},
                              const std::optional<EcctRegion>& ecct_region = std::nullopt);

// The evaluator header's spec (solvers/emit/evaluator_codegen.h, SPEC §7) of `build` built with
// `options` for `model`: V, its verified level, the post-fault SEP, the model's states and
// parameters, and the banner inputs (model file, φ, arithmetic, level status and directions).
// Name "lyapkit_v" until the caller sets spec.name. Throws Error as verified_level when the
// level is not verified.
EvaluatorSpec zubov_evaluator_spec(const ModelFile& model, const ZubovLyapunovN& build,
                                   const ZubovLyapunovNOptions& options);

}  // namespace lyapkit
