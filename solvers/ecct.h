// Estimated critical clearing time for any Lyapunov function and level (SPEC §4, "Estimated
// CCT"): along the fault-on trajectory (both switching jumps), the first t at which the
// post-clearing state reaches V = c; compared with the real CCT of solvers/cct.h.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "lib/model.h"
#include "lib/polynomial.h"
#include "solvers/cct.h"

namespace lyapkit {

// V(x), x = (δ − δ_s, ω) in shifted coordinates.
using ScalarField = std::function<double(const Vec2&)>;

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
  std::optional<double> ecct;   // s; empty when V < c up to t_max
  std::optional<double> cct;    // s, real CCT by simulation; empty when none up to its t_max
  std::optional<double> error;  // (real − estimated)/real
  bool conservative = false;    // both known and ecct ≤ cct
  std::string message;
};

// First fault duration t ≤ t_max with V(post-clearing state − (δ_s, 0)) = c, or empty.
// Throws Error for invalid options (validate) or a c that is not finite.
std::optional<double> estimated_cct(const GflModel& model, const ScalarField& V, double c,
                                    const EcctOptions& options = {});

// An estimate beside the real CCT: error = (real − estimated)/real and `conservative` (both the
// eCCT and the real CCT known and ecct ≤ cct: an eCCT or CCT beyond its t_max is not known to be
// conservative), with the message. `stays` says, for the message, what holds for every fault
// duration up to t_max when there is no eCCT (e.g. "V stays below c = 0.85").
EcctResult compare_with_real_cct(const std::optional<double>& ecct, const CctResult& real,
                                 const std::string& stays, const EcctOptions& options);
// The built-in's `stays`: "V stays below c = C".
std::string below_level(double c);

// estimated_cct and real_cct side by side.
EcctResult ecct(const GflModel& model, const ScalarField& V, double c,
                const EcctOptions& options = {});
EcctResult ecct(const GflModel& model, const Polynomial2& V, double c,
                const EcctOptions& options = {});

}  // namespace lyapkit
