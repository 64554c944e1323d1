// What `lyapkit atrm` prints (SPEC §4, §8): an ATRM run (solvers/methods/atrm.h) on `scenario`,
// the built-in GFL's or a model file's (named `model`), as one JSON object or as the command's
// lines. The run's wall time is the caller's (`seconds`).
#pragma once

#include <string>

#include "solvers/methods/atrm.h"

namespace lyapkit {

struct AtrmReport {
  const FaultScenario& scenario;
  std::string model;  // "gfl" for the built-in
  AtrmResult result;
  double seconds = 0;

  // Both: k0, start_level, sound_start, degrees, t_s, degree, reported, v0, level, ecct, cct,
  // error, ecct_message, sampled, certified, decision, certify, conservative (null without a
  // [fault] stage), expansions, message, coefficients. A swing form's run (System::swing_form:
  // the built-in) adds rf_ohm, area, each expansion's level, status, area, error and adaptive
  // run, start_vdot_positive_arcs (where V0 is not a Lyapunov function on {V0 = k0});
  // coefficients are [i, j, value]. A model file adds model, states, units, sep, check_c,
  // level_sampled, coverage, coverage_note, reference; coefficients are [alpha, value].
  std::string to_json() const;
  std::string report() const;
};

}  // namespace lyapkit
