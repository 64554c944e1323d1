// What a Zubov V^(M) is worth. For the built-in GFL model (SPEC §4): its figures at the certified
// level — the decision a controller's header makes (SPEC §7) — and, beside them and labelled,
// at the sampled critical level of the ray search. For a model file (SPEC §8, ZubovAssessmentN
// below): the same at its sampled level against its reference domain. Every front end (zubov,
// sweeps, Python) reports these.
#pragma once

#include <optional>
#include <string>

#include "lib/gfl/model.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/certify/certify.h"
#include "solvers/domain/coverage.h"
#include "solvers/domain/reference_domain.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/zubov_lyapunov.h"

namespace lyapkit {

// A level's figures: eCCT against the real CCT, the area of the star-shaped part of {V < c}
// (rad²/s) and its coverage of the exact (TRM) domain. Empty c: no such level (then no figures).
struct ZubovLevelFigures {
  std::optional<double> c;
  EcctResult e;
  std::optional<double> area;
  Coverage coverage;
};

struct ZubovAssessmentOptions {
  bool prove = true;  // false: no certificate, the certified figures empty (`--uncertified`)
  CertifyOptions certify = decision_certify_options(2);
  EcctOptions ecct;
  CriticalLevelOptions area;  // the rays of the areas (verify_rays)
};

struct ZubovAssessment {
  ZubovLevelFigures certified;  // at c_certified: empty when not proved or no level certifies
  ZubovLevelFigures sampled;    // at the sampled critical level (not proved)
  std::optional<CertifyResult> certificate;  // empty when not proved (or no sampled level)
  bool proved = false;                       // the proof was asked for (options.prove)
  std::string certificate_message;           // the proof's summary, or why there is none
  // The certified level's eCCT and the real CCT both known, eCCT ≤ CCT.
  bool conservative() const { return certified.c && certified.e.conservative; }
};

// Certifies V at the sampled level (certify(), with its level search) unless !options.prove,
// then the figures at both levels. Throws Error as certify(), ecct() and sublevel_area() do for
// bad options.
ZubovAssessment assess_zubov(const GflModel& model, const ZubovLyapunov& build,
                             const ExactArea& exact, const ZubovAssessmentOptions& options = {});

// The assessment as the fields of `lyapkit zubov --json` (text of one JSON object): decision
// ("certified", or "sampled" when not proved), certified, c (the certified level), the certified
// figures ecct, cct, error, ecct_message, area (rad²/s), coverage, coverage_note, conservative,
// certificate_message, certify (the certificate, to_json) and `sampled`: the same figures at the
// sampled level with its c, x_star, check_passed, level_status, level_message and a note that
// they are not proved. `level` is the sampled critical level a was assessed at.
std::string to_json(const ZubovAssessment& a, const CriticalLevelResult& level);

struct ZubovAssessmentNOptions {
  EcctOptions ecct;               // eCCT and real CCT (solvers/flow/ecct.h)
  DomainSampleOptions reference;  // n > 2: the simulated reference domain (reference_domain.h)
  CriticalLevelOptions region =
      CriticalLevelOptions::metric_rays();  // n = 2: the rays of the region's area (sublevel_area)
};

// What a Zubov estimate of a model file is worth: eCCT against the real CCT (with a [fault]
// stage and a level whose sampled check passed), its coverage of the reference domain, and the
// verdicts (ZubovVerdict; conservative needs the eCCT). The reference is, for 2 states, the exact
// domain by trajectory reversing (solvers/domain/trm.h, default box): coverage is the region's
// share of its area (solvers/domain/coverage.h); for n > 2 states, the simulated sample: coverage
// is the share of its settled points inside the region.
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
ZubovAssessmentN assess_zubov(const ModelFile& model, const ZubovLyapunov& build,
                              const ZubovAssessmentNOptions& options = {},
                              const std::optional<EcctRegion>& ecct_region = std::nullopt);

// The same for a model file (SPEC §8): the sampled level's assessment (assess_zubov of
// this header) and, for n <= kMaxCertifyStates states, the certificate (certify.h) and
// the assessment at the certified level.
struct ZubovAssessmentFile {
  ZubovAssessmentN sampled;
  std::optional<ZubovAssessmentN> certified;  // at c_certified; empty: none
  std::optional<CertifyResult> certificate;   // empty: not proved
  bool proved = false;                        // the proof was asked for and n <= 3
  std::string certificate_message;
  // The certified level's eCCT and the real CCT both known, eCCT ≤ CCT.
  bool conservative() const {
    return certified && certified->ecct && certified->ecct->conservative;
  }
};

// Certifies V at the sampled level when `prove` and the model has at most kMaxCertifyStates
// states, and assesses both levels. Throws Error as assess_zubov and certify (certify.h).
ZubovAssessmentFile assess_zubov(const ModelFile& model, const ZubovLyapunov& build, bool prove,
                                 const ZubovAssessmentNOptions& options = {});

// The JSON fields of `lyapkit zubov --model --json` that describe the assessment (text): as the
// built-in's to_json (decision, certified, c, ecct, cct, error, ecct_message, coverage,
// coverage_note, conservative — null without a [fault] stage —, certificate_message, certify,
// sampled {…}) and `reference` (method, and for 2 states area and region_area, for more points
// and settled).
std::string to_json(const ZubovAssessmentFile& a, const ModelFile& model,
                    const CriticalLevelResult& level);

}  // namespace lyapkit
