// Does a candidate function actually decrease on its claimed region? A sampled search for
// the worst violation of V̇ < 0 inside {V < c}, for functions without a polynomial form (the
// energy function, ABLM), to show the negative-damping problem instead of hiding it.
#pragma once

#include <optional>
#include <vector>

#include "lib/units.h"
#include "solvers/flow/ecct.h"
#include "solvers/level/critical_level.h"

namespace lyapkit {

struct LyapunovViolation {
  Eigen::Vector2d x;  // shifted coordinates (δ − δ_s, ω)
  double vdot;        // V̇(x) > 0
  double value;       // V(x) < c
};

struct LyapunovCheckOptions {
  double delta_max = kPi;   // rad, sampled |δ − δ_s| ≤ delta_max
  double omega_max = 40.0;  // rad/s
  int samples = 201;        // per axis, odd, 3..kMaxCheckSamples

  // Throws Error("WHERE: FIELD must be ..., got X") unless delta_max and omega_max
  // are finite and > 0 and samples is odd in 3..kMaxCheckSamples.
  void validate(const char* where) const;
};
inline constexpr int kMaxCheckSamples = 10001;  // samples² grid points are stored

// Every sample of the origin's connected part of {V < c} (on a grid of the box) where
// V̇ = ∇V·f (central differences along f) is positive, in flood-fill order from the origin;
// empty when V̇ ≤ 0 at every sample of that region. Throws Error for invalid options (validate).
std::vector<LyapunovViolation> lyapunov_violations(const ScalarField& V, double c,
                                                   const VectorField& f,
                                                   const LyapunovCheckOptions& options = {});

// The violation with the largest V̇ (the first such in the list), or empty for none.
std::optional<LyapunovViolation> worst_violation(const std::vector<LyapunovViolation>& violations);

}  // namespace lyapkit
