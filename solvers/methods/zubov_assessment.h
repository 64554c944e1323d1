// What a Zubov V^(M) of the built-in GFL model is worth (SPEC §4): its figures at the certified
// level — the decision a controller's header makes (SPEC §7) — and, beside them and labelled,
// at the sampled critical level of the ray search. Every front end (zubov, sweeps, Python)
// reports these.
#pragma once

#include <optional>
#include <string>

#include "lib/gfl/model.h"
#include "solvers/certify/certified_evaluator.h"
#include "solvers/certify/certify.h"
#include "solvers/domain/coverage.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"
#include "solvers/methods/zubov_lyapunov.h"
#include "solvers/methods/zubov_lyapunov_n.h"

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

// The same for a model file (SPEC §8): the sampled level's assessment (assess_zubov of
// zubov_lyapunov_n.h) and, for n <= kMaxCertifyStates states, the certificate (certify.h) and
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
ZubovAssessmentFile assess_zubov(const ModelFile& model, const ZubovLyapunovN& build, bool prove,
                                 const ZubovAssessmentNOptions& options = {});

// The JSON fields of `lyapkit zubov --model --json` that describe the assessment (text): as the
// built-in's to_json (decision, certified, c, ecct, cct, error, ecct_message, coverage,
// coverage_note, conservative — null without a [fault] stage —, certificate_message, certify,
// sampled {…}) and `reference` (method, and for 2 states area and region_area, for more points
// and settled).
std::string to_json(const ZubovAssessmentFile& a, const ModelFile& model,
                    const CriticalLevelResult& level);

}  // namespace lyapkit
