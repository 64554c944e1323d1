// Fate of a trajectory of one stage of any System (SPEC §2): settles on the SEP shifted by whole
// periods of its periodic states (StateInfo::period; the GFL's δ: SEP k = δ_s + 2πk), or loss of
// synchronism / divergence.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lib/system.h"
#include "solvers/flow/integrator.h"

namespace lyapkit {

struct ClassifyOptions {
  double t_max = 60.0;       // s; a trajectory not settled by then is LOS
  int max_revolutions = 12;  // a periodic state beyond this many periods from the SEP is LOS
  // Half-width of the capture set along the first state (its unit): deep inside the linearised
  // basin, from where convergence is certain (see classify).
  double capture_radius = 1e-2;
  OdeOptions ode;
  bool record_path = false;  // keep the trajectory in Outcome::path

  // Throws Error("WHERE: FIELD must be ..., got X") unless t_max is in (0, kMaxClassifyTime]
  // s, max_revolutions in [1, kMaxRevolutions], capture_radius finite and > 0, and ode valid.
  void validate(const char* where) const;
};
inline constexpr double kMaxClassifyTime = 1e4;  // s
inline constexpr int kMaxRevolutions = 1000;
// A non-periodic state this far (in its unit) from the SEP has diverged: LOS.
inline constexpr double kDivergedDistance = 1e6;

struct Outcome {
  bool settled = false;
  int sep_index = 0;  // k of the SEP it settles on (periods of the first periodic state)
  double t = 0;       // s, time at capture or at the LOS decision
  std::string reason;
  int slips = 0;  // signed whole periods of the first periodic state from x0 at the decision
  // Per state, the whole periods by which the SEP it settled on is shifted (0 for a
  // non-periodic state); empty when not settled.
  std::vector<int> shifts = {};
  // With ClassifyOptions::record_path: x0 and the state after every accepted step, to the
  // decision (absolute states).
  std::vector<Eigen::VectorXd> path = {};
};

// Integrates `stage` from x0 (absolute states) and classifies against its stable equilibrium
// `sep`:
// - settled on SEP k once e = x − sep − Σ_i k_i T_i e_i (k_i the nearest whole number of
//   periods T_i of each periodic state i) is in the capture set: for a System in the swing form
//   (System::swing_form, eq. (3): the built-in GFL stages) the box |e_δ| < capture_radius,
//   |ω| < capture_radius·ω_n (ω_n the SEP's natural frequency), for any other System the
//   linearisation's Lyapunov ellipsoid
//   eᵀPe < ρ (AᵀP + PA = −I, A the Jacobian at sep) of half-width capture_radius along the
//   first state;
// - LOS when a periodic state runs more than options.max_revolutions periods from sep, a
//   non-periodic state more than kDivergedDistance from it, the state becomes non-finite, or
//   t_max passes without settling.
// Throws Error for invalid options (ClassifyOptions::validate), sep or x0 of the wrong size or
// not finite, and a sep whose linearisation is not Hurwitz.
Outcome classify(const System& stage, const Eigen::VectorXd& sep, const Eigen::VectorXd& x0,
                 const ClassifyOptions& options = {});

// The capture ellipsoid of classify for a System: P and ρ, so that settled means eᵀPe < ρ.
// Throws Error as classify for sep, and for a capture_radius that is not finite and > 0.
struct CaptureEllipsoid {
  Eigen::MatrixXd P;
  double rho = 0;
};
CaptureEllipsoid capture_ellipsoid(const System& stage, const Eigen::VectorXd& sep,
                                   double capture_radius);

}  // namespace lyapkit
