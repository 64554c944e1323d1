// Estimated critical clearing time of any FaultScenario for a region of a Lyapunov function
// (SPEC §4, paper §IV "Estimated CCT"): along the fault-on trajectory, with the jumps at
// inception and clearing, the first fault duration t at which the post-clearing state x⁺(t)
// leaves the region; compared with the real CCT of solvers/flow/cct.h (error = (real −
// estimated)/real, conservative = eCCT ≤ real CCT). A region is one of:
// - a level crossing {V < c} (EcctRegion::level_crossing): the first t with V(x⁺ − x_s) = c,
//   event located on the integrator's dense output (the built-in's Table III estimate);
// - a membership test on absolute states, the decision of the generated header's NAME_is_inside
//   (SPEC §7), not a V = c crossing: a clearing jump can land the state in a far valley of V
//   below c, outside the region (model files).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>

#include "lib/lyapunov_region.h"
#include "lib/poly/polynomial.h"
#include "lib/system.h"
#include "solvers/flow/cct.h"

namespace lyapkit {

// V(e) at e = x − x_s, the state shifted to the post-fault SEP.
using ScalarField = std::function<double(const StateRef& e)>;

struct EcctOptions {
  double t_max = 2.0;  // s, longest fault duration searched
  // max_step keeps a brief excursion above c from hiding inside one step; event_tol ≤ 1e-6 s.
  OdeOptions ode{1e-10, 1e-12, 1e-3, 1e-4, 1e-9};
  CctOptions cct;  // real CCT (and switching_jumps, used for the estimate too)

  // Throws Error("WHERE: FIELD must be ..., got X") unless t_max is in (0, kMaxClearingTime]
  // s and ode (OdeOptions::validate) and cct (CctOptions::validate) are valid.
  void validate(const char* where) const;
};

// The options of a command's t_max (`--t-max S`, Python's t_max=): the eCCT searched up to S and
// the real CCT up to max(S, its default 2 s); empty: the defaults. Throws Error("WHERE: t_max
// must be in (0, kMaxClearingTime] s, got X") (validate).
EcctOptions ecct_options(const std::optional<double>& t_max, const char* where);

struct EcctResult {
  std::optional<double> ecct;   // s; empty when x⁺ stays in the region up to t_max
  std::optional<double> cct;    // s, real CCT by simulation; empty when none up to its t_max
  std::optional<double> error;  // (real − estimated)/real
  bool conservative = false;    // both known and ecct ≤ cct
  std::string message;
};

// The region an eCCT is of: a membership test (contains, name) or, when V is set, a level
// crossing V = c.
struct EcctRegion {
  std::function<bool(const Eigen::VectorXd& x)> contains;  // on absolute states
  std::string name;  // e.g. "the sampled region {V <= 0.72} (segment test, not proved)"
  ScalarField V;
  double c = 0;

  static EcctRegion level_crossing(ScalarField V, double c);
};

// The sampled region of V at c (LyapunovRegion::contains with the post-fault stage's periods
// and the level search's radius: the decision of NAME_is_inside_sampled). Throws Error for V of
// another dimension or c not finite.
EcctRegion sampled_ecct_region(const FaultScenario& scenario, const Polynomial& V, double c,
                               double radius = kLevelRadius);

// First fault duration t ≤ options.t_max at which x⁺(t) (clearing jump applied when
// options.cct.switching_jumps) leaves `region`, or empty. 0 when x⁺ at inception is already
// outside. A level crossing is located by the integrator's event (to options.ode.event_tol); a
// membership test is applied to the states after every accepted step (steps ≤
// options.ode.max_step), and the first interval from a state inside to one outside is bisected
// (by integrating from its start) to options.ode.event_tol, the end outside returned. Throws
// Error for a region without V or test, a level c that is not finite, invalid options (t_max not
// in (0, kMaxClearingTime] s, OdeOptions, CctOptions, ClassifyOptions), a scenario without a
// fault stage (naming it), and a fault-on trajectory that becomes non-finite inside the region.
std::optional<double> estimated_cct(const FaultScenario& scenario, const EcctRegion& region,
                                    const EcctOptions& options = {});

// An estimate beside the real CCT: error = (real − estimated)/real and `conservative` (both the
// eCCT and the real CCT known and ecct ≤ cct: an eCCT or CCT beyond its t_max is not known to be
// conservative), with the message. `stays` says, for the message, what holds for every fault
// duration up to t_max when there is no eCCT (e.g. "V stays below c = 0.85").
EcctResult compare_with_real_cct(const std::optional<double>& ecct, const CctResult& real,
                                 const std::string& stays, const EcctOptions& options);
// A level crossing's `stays`: "V stays below c = C".
std::string below_level(double c);

// estimated_cct and real_cct side by side; without an eCCT the message says that V stays below
// c (level crossing) or that the post-clearing state stays in the region (named).
EcctResult ecct(const FaultScenario& scenario, const EcctRegion& region,
                const EcctOptions& options = {});

}  // namespace lyapkit
