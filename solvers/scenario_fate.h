// Fate of a trajectory of any System (the n-state counterpart of solvers/classify.h): settles
// on the SEP shifted by whole periods of its periodic states (StateInfo::period), or loss of
// synchronism / divergence.
#pragma once

#include <Eigen/Core>

#include "lib/system.h"
#include "solvers/classify.h"

namespace lyapkit {

// A non-periodic state this far (in its unit) from the SEP has diverged: LOS.
inline constexpr double kDivergedDistance = 1e6;

// Integrates `stage` from x0 (absolute states) and classifies against its stable equilibrium
// `sep`:
// - settled on SEP k once e = x − sep − Σ_i k_i T_i e_i (k_i the nearest whole number of
//   periods T_i of each periodic state i) lies in the linearisation's Lyapunov ellipsoid
//   eᵀPe < ρ (AᵀP + PA = −I, A the Jacobian at sep) whose half-width along the first state is
//   options.capture_radius (in that state's unit): deep inside the linearised basin.
//   sep_index and slips count periods of the first periodic state (0 without one); shifts
//   holds every k_i;
// - LOS when a periodic state runs more than options.max_revolutions periods from sep, a
//   non-periodic state more than kDivergedDistance from it, the state becomes non-finite, or
//   t_max passes without settling.
// Throws Error for invalid options (ClassifyOptions::validate), sep or x0 of the wrong size or
// not finite, and a sep whose linearisation is not Hurwitz.
Outcome classify_n(const System& stage, const Eigen::VectorXd& sep, const Eigen::VectorXd& x0,
                   const ClassifyOptions& options = {});

// The capture ellipsoid of classify_n: P and ρ, so that settled means eᵀPe < ρ. Throws Error
// as classify_n for sep, and for a capture_radius that is not finite and > 0.
struct CaptureEllipsoid {
  Eigen::MatrixXd P;
  double rho = 0;
};
CaptureEllipsoid capture_ellipsoid(const System& stage, const Eigen::VectorXd& sep,
                                   double capture_radius);

}  // namespace lyapkit
