// The results of `lyapkit simulate` (SPEC §5): a run of Fig. 1 with its options and the reset
// trigger it decided with, and a post-fault run from one state (`--from`) with the trigger's
// decision there. Each writes the command's JSON object and text.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "solvers/flow/classify.h"
#include "solvers/gfl/reset_trigger.h"
#include "solvers/gfl/simulation.h"
#include "solvers/methods/zubov_lyapunov.h"

namespace lyapkit {

struct SimulationReport {
  SimulationOptions options;
  ZubovLyapunovOptions zubov;  // the trigger's construction (degree, φ)
  ResetTrigger trigger;
  SimulationResult result;
  double sep_delta = 0;    // rad, δ_s of the post-fault stage
  std::string trace_path;  // where the trace CSV was written; empty: none
  double seconds = 0;

  // The run's figures, the trigger's decision, the options and the LVRT rule (when on).
  std::string to_json() const;
  // The run as a table: the rules, the decision at the LVRT exit, the reset, the outcome.
  std::string report() const;
};

struct PostFaultRunReport {
  Vec2 from = Vec2::Zero();  // (δ absolute, ω) the post-fault dynamics start at
  ZubovLyapunovOptions zubov;
  ResetTrigger trigger;
  double v = 0;                 // the trigger's V at `from`
  bool inside = false;          // the trigger's decision there (its region)
  bool inside_sampled = false;  // the sampled segment test there (not proved)
  Outcome fate;                 // classify from `from`, with the path
  double sep_delta = 0;
  double seconds = 0;

  // from, v, the decision, the fate (settled, k, outcome, t_decided, trajectory).
  std::string to_json() const;
  // V and the decision, the sampled test, the outcome.
  std::string report() const;
};

// The post-fault dynamics of the GFL scenario (gfl_scenario) from `from` (classify, path
// recorded) and the trigger's V and decisions there; seconds left 0.
PostFaultRunReport post_fault_run(const FaultScenario& scenario, const ZubovLyapunovOptions& zubov,
                                  const ResetTrigger& trigger, const Vec2& from);

}  // namespace lyapkit
