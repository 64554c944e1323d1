// The single-machine GFL converter model of SPEC §1 (paper eq. (1)-(3)): three stages, their
// reduced PLL dynamics, equilibria and the switching jump of ω at fault inception and clearing.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <optional>
#include <string>

#include "lib/gfl/params.h"
#include "lib/system.h"

namespace lyapkit {

// One stage's network reduced to the PLL's view, eq. (1)-(3). Angles in rad, ω in rad/s.
struct StageModel {
  std::complex<double> Zl_eff;   // Z_l' = Z_l, or Z_l ∥ R_f during the fault
  double Zeq1 = 0, theta1 = 0;   // Z_eq1∠θ1 = Z_l' / (Z_g + Z_l')
  double Zeq2 = 0, theta2 = 0;   // Z_eq2∠θ2 = Z_l' Z_g / (Z_l' + Z_g) + Z_c
  double Pm = 0, Pe = 0, D = 0;  // eq. (3) coefficients, rad/s^2 and 1/s
  double Ug = 0, Ic = 0, phi_I = 0, Kp = 0, Ki = 0;

  // q-axis PCC voltage U_cq(δ), eq. (2), p.u.
  double ucq(double delta) const;
  // Right-hand side of eq. (3): (dδ/dt, dω/dt).
  Eigen::Vector2d rhs(const Eigen::Vector2d& x) const;
  // ∂(rhs)/∂(δ, ω) at x.
  Eigen::Matrix2d jacobian(const Eigen::Vector2d& x) const;
  // Eq. (3) as a SwingForm (lib/system.h).
  SwingForm swing_form() const { return {Pm, Pe, D, theta1}; }
  // Equilibria exist iff |P_m| < P_e.
  bool has_equilibrium() const;
  // SEP angle δ_s = θ1 + asin(P_m/P_e) and UEP angle δ_u = θ1 + π − asin(P_m/P_e), rad
  // (every 2π shift is an equilibrium too). Empty when there is no equilibrium.
  std::optional<double> sep_delta() const;
  std::optional<double> uep_delta() const;
};

// One stage's reduced network from params, without validation (GflModel validates).
StageModel make_stage(const Params& params, Stage stage);

// The validated model: pre/post-fault stage (identical, Z_l' = Z_l) and fault stage.
class GflModel {
 public:
  // Validates params; throws Error if a parameter is invalid, a stage's network is resonant
  // (Z_eq1 or Z_eq2 infinite or above 1e3 p.u.) or the pre-/post-fault system has no
  // equilibrium (|P_m| ≥ P_e).
  explicit GflModel(const Params& params);

  const Params& params() const { return params_; }
  const StageModel& stage(Stage stage) const;
  // The operating point: SEP and nearest UEP of the pre-/post-fault system, rad.
  double sep_delta() const { return sep_; }
  double uep_delta() const { return uep_; }
  // ω just after switching from stage `from` to stage `to` at angle δ (δ and the PLL
  // integrator are continuous): ω⁺ = ω⁻ + K_p (U_cq,to(δ) − U_cq,from(δ)).
  double jump(double delta, double omega, Stage from, Stage to) const;
  // State at fault inception: pre-fault SEP with the inception jump applied.
  Eigen::Vector2d fault_start() const;

 private:
  Params params_;
  StageModel normal_, fault_;
  double sep_ = 0, uep_ = 0;
};

// Short-circuit ratio used by lyapkit: 1/|Z_eq2| of the pre-fault stage (the Thevenin
// impedance seen from the converter, p.u. on the converter rating).
double scr(const GflModel& model);
inline constexpr const char* kScrDefinition = "1/|Z_eq2| (pre-fault, p.u.)";
}  // namespace lyapkit
