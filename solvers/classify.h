// Fate of a trajectory of one stage's dynamics (SPEC §2): settles on SEP k (δ_s + 2πk), or
// loss of synchronism (LOS: ω does not settle and δ runs away).
#pragma once

#include <string>
#include <vector>

#include "lib/model.h"
#include "solvers/integrator.h"

namespace lyapkit {

struct ClassifyOptions {
  double t_max = 60.0;       // s; a trajectory not settled by then is LOS
  int max_revolutions = 12;  // |δ − δ_s| beyond this many 2π slips is LOS
  // Settled on SEP k once |δ − δ_s − 2πk| < capture_radius (rad) and
  // |ω| < capture_radius·ω_n (rad/s), ω_n the SEP's natural frequency: deep inside the
  // linearised basin, from where convergence is certain.
  double capture_radius = 1e-2;
  OdeOptions ode;
  bool record_path = false;  // keep the trajectory in Outcome::path

  // Throws Error("WHERE: FIELD must be ..., got X") unless t_max is in (0, kMaxClassifyTime]
  // s, max_revolutions in [1, kMaxRevolutions], capture_radius finite and > 0, and ode valid.
  void validate(const char* where) const;
};
inline constexpr double kMaxClassifyTime = 1e4;  // s
inline constexpr int kMaxRevolutions = 1000;

struct Outcome {
  bool settled = false;
  int sep_index = 0;  // k of the SEP it settles on (when settled)
  double t = 0;       // s, time at capture or at the LOS decision
  std::string reason;
  int slips = 0;  // signed whole 2π turns of δ from x0 at capture or at the LOS decision
  // classify_n (solvers/scenario_fate.h) only: per state, the whole periods by which the SEP it
  // settled on is shifted (0 for a non-periodic state); empty when not settled.
  std::vector<int> shifts = {};
  // With ClassifyOptions::record_path: x0 and the state after every accepted step, to the
  // decision (absolute δ in rad, ω in rad/s).
  std::vector<Vec2> path = {};
};

// Integrates the stage's eq. (3) from x0 (absolute δ in rad, ω in rad/s) and classifies.
// sep_delta is the stage's SEP angle δ_s. Throws Error for invalid options (validate) or a
// non-finite sep_delta or x0.
Outcome classify(const StageModel& stage, double sep_delta, const Vec2& x0,
                 const ClassifyOptions& options = {});

}  // namespace lyapkit
