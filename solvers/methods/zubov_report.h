// What `lyapkit zubov --model` and Python's zubov(model=) print for a model file's V^(M) (SPEC §8):
// the assessment's fields (solvers/methods/zubov_assessment.h) with the model's states, V's terms
// and the options it was built with; as one JSON object or as the command's lines.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/params.h"
#include "solvers/methods/phi_tuning.h"
#include "solvers/methods/zubov_assessment.h"

namespace lyapkit {

// A model file's `lyapkit zubov --model` run: V^(M), the options it was built with, and its
// assessment.
struct ZubovModelRun {
  ModelFile model;
  ZubovLyapunovOptions options;
  ZubovLyapunov build;
  ZubovAssessment a;
  double seconds = 0;  // of the build and the assessment

  // The fields of a.to_json() and model, states, units, sep, degree, phi, form ("v", "w"),
  // arithmetic ("exact", "double"), zubov_status, coefficients ([alpha, value]) and seconds.
  std::string to_json() const;
  // The same as the lines of `lyapkit zubov --model` (ending with `seconds`).
  std::string report() const;
};

// Builds V^(M) of the model (build_zubov_lyapunov, `progress` told as it goes) and assesses it
// (assess_zubov). Throws Error as those do.
ZubovModelRun zubov_model_run(const ModelFile& model, const ZubovLyapunovOptions& options,
                              const ZubovAssessmentOptions& assessment,
                              const std::function<void(const std::string&)>& progress = {});

// One degree of the built-in GFL's `lyapkit zubov`: V^(M), its sampled level and its assessment.
struct ZubovRow {
  int degree = 0;
  std::array<double, 3> phi{};
  ZubovResult zu;
  ZubovAssessment a;   // the certified figures, and the sampled ones beside (at a.level)
  double seconds = 0;  // of this degree
};

// The built-in GFL's `lyapkit zubov` run: one row, or one per degree of a sweep, with what they
// were computed with.
struct ZubovRows {
  Params params;
  std::vector<ZubovRow> rows;
  std::string phi_terms;  // the further φ terms as given ("i,j,c;..."), empty if none
  ZubovForm form = ZubovForm::kV;
  Arithmetic arithmetic = Arithmetic::kExact;
  std::optional<PhiTuningResult> tuned;  // φ searched (tune_phi) before the rows
  ExactArea exact;                       // the exact domain, for the coverage figures
  double seconds = 0;                    // of the whole run
};

// `lyapkit zubov --json`: one row's fields (a.to_json(), degree, phi, phi_terms, form,
// arithmetic, zubov_status, seconds, c_v for form w, coefficients [i, j, value]) with rf_ohm,
// trm_area, tuned_phi and the run's seconds; for several rows {rf_ohm, rows (without
// coefficients), trm_area, tuned_phi, seconds}.
std::string to_json(const ZubovRows& run);

// The same as `lyapkit zubov`'s lines: the title, then one row's figures (with the paper's
// Table III eCCT where it has one) or the table of a degree sweep.
std::string report(const ZubovRows& run);

}  // namespace lyapkit
