// What a Zubov V^(M) is worth, for the built-in GFL model (SPEC §4) and for a model file (SPEC
// §8) alike: its figures at the certified level — the decision a controller's header makes (SPEC
// §7) — and, beside them and labelled, at the sampled critical level of the ray search. Every
// front end (zubov, sweeps, Python) reports these.
#pragma once

#include <optional>
#include <string>

#include "solvers/certify/certify.h"
#include "solvers/domain/coverage.h"
#include "solvers/domain/reference_domain.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/zubov_lyapunov.h"

namespace lyapkit {

// A level's figures: eCCT against the real CCT, for 2 states the area of the star-shaped part of
// {V < c} (product of the states' units; rad²/s for the GFL), and its coverage of the reference
// domain. Empty c: no such level (then no figures).
struct ZubovLevelFigures {
  std::optional<double> c;
  // Empty: no level, no [fault] stage, or (model files) a sampled level whose check failed.
  std::optional<EcctResult> e;
  std::optional<double> area;
  Coverage coverage;
};

struct ZubovAssessmentOptions {
  bool prove = true;  // false: no certificate, the certified figures empty (`--uncertified`)
  EcctOptions ecct;   // eCCT and real CCT (solvers/flow/ecct.h)
  // The rays of the region's area (sublevel_area, 2 states) and of the sampled eCCT region;
  // empty: the model's own level search (ZubovLyapunovOptions::level_search).
  std::optional<CriticalLevelOptions> area;
  DomainSampleOptions reference;  // n > 2: the simulated reference domain (reference_domain.h)
  // 2 states: the exact domain, when the caller has it (once per parameter point of a sweep);
  // empty: exact_domain_area(scenario).
  std::optional<ExactArea> exact;
};

// The reference domain of 2 states is the exact one by trajectory reversing (solvers/domain/trm.h,
// default box): coverage is the region's share of its area (solvers/domain/coverage.h); for n > 2
// states it is a simulated sample: coverage is the share of its settled points inside the region.
struct ZubovAssessment {
  CriticalLevelResult level;                   // the sampled critical level (the build's)
  ZubovLevelFigures sampled;                   // at level.c (not proved)
  std::optional<ZubovLevelFigures> certified;  // at c_certified: empty when none
  std::optional<CertifyResult> certificate;    // empty when not proved (or no sampled level)
  bool proved = false;  // the proof was asked for and the model has <= kMaxCertifyStates states
  std::string certificate_message;  // the proof's summary, or why there is none
  bool fault = true;                // the scenario has a [fault] stage (else no CCT)
  ExactArea exact;                  // 2 states: the exact domain
  DomainSample sample;              // n > 2: the sample the coverage is of
  // A model file's reference, as reports name it; empty for the built-in GFL, whose run reports
  // the exact domain itself (trm_area).
  std::optional<std::string> reference_method;

  // The certified level's eCCT and the real CCT both known, eCCT ≤ CCT.
  bool conservative() const { return certified && certified->e && certified->e->conservative; }

  // The fields of `lyapkit zubov --json` that describe the assessment (text of one JSON object):
  // decision ("certified", or "sampled" when not proved), certified, c (the certified level), the
  // certified figures ecct, cct, error, ecct_message, coverage, coverage_note, conservative (null
  // without a [fault] stage), certificate_message, certify (the certificate, to_json) and
  // `sampled`: the same figures at the sampled level with its c, x_star, check_passed,
  // level_status, level_message and a note that they are not proved. The built-in's figures have
  // their area (rad²/s); a model file's have `reference` instead (method, and for 2 states area
  // and region_area, for more points and settled).
  std::string to_json() const;
};

// Certifies V at the sampled level (certify(), with its level search and
// decision_certify_options) when options.prove and the model has at most kMaxCertifyStates
// states, then the figures at both levels. The built-in GFL's eCCT is by level crossing of V,
// computed at every level found; a model file's is of the sampled region (sampled_ecct_region)
// or the certified one (certified_ecct_region), computed when the level passed its check. Throws
// Error as certify(), ecct(), sample_reference_domain and sublevel_area do for bad options.
ZubovAssessment assess_zubov(const FaultScenario& scenario, const ZubovLyapunov& build,
                             const ZubovAssessmentOptions& options = {});

}  // namespace lyapkit
