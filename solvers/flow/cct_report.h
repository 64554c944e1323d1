// The result of `lyapkit cct` (SPEC §3): the real CCT of one model file's fault scenario, or of
// the built-in GFL converter at each fault resistance beside the paper's Table II. It writes
// the command's JSON object and its text.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "solvers/flow/cct.h"

namespace lyapkit {

// One real CCT of the report.
struct CctCase {
  double rf_ohm = 0;                // ohm, the built-in's fault resistance
  std::optional<double> paper_cct;  // s, Table II's real CCT (Table VI parameters, jumps on)
  CctResult result;
};

// The model file a report is of.
struct CctModelFile {
  std::string name, source;
  int states = 0;
  bool has_jump = false;  // the scenario has a jump map
};

struct CctReport {
  std::optional<CctModelFile> model;  // empty: the built-in GFL converter, a case per R_f
  bool switching_jumps = true;        // CctOptions::switching_jumps
  double tolerance = 0;               // s, CctOptions::tolerance
  std::vector<CctCase> cases;         // one for a model file

  // A model file: its name, source and states with the case's CctResult::to_json keys. The
  // built-in: per case rf_ohm, those keys and paper_cct (when known); one object for one case,
  // else {"results": [...]}.
  std::string to_json() const;
  // The heading line(s), then per case its line; the built-in's table has the paper's value and
  // the difference from it in %.
  std::string report() const;
};

// The case of the built-in at `params` (its R_f): Table II's value when the parameters are
// Table VI's and the jumps are on; the result is left to fill.
CctCase gfl_cct_case(const Params& params, const CctOptions& options);

}  // namespace lyapkit
