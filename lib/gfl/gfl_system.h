// The built-in GFL converter model (paper eq. (1)-(3), Table VI) as a System and a
// FaultScenario. The right-hand side is written once, as a template on the scalar type:
// double gives the numbers (identical to StageModel::rhs), GiNaC::ex the expressions whose series
// tests/symbolic/taylor_system_test.cpp checks taylor_gfl against (the pattern of Ceres'
// templated cost functors).
#pragma once

#include <array>
#include <cmath>

#include "lib/gfl/model.h"
#include "lib/system.h"

namespace lyapkit {

// Eq. (3) of `stage` at (δ, ω): (dδ/dt, dω/dt) = (ω, P_m − P_e sin(δ − θ1) − D cos(δ − θ1) ω).
// T needs +, −, * with double and sin/cos found by argument-dependent lookup or std::.
template <class T>
std::array<T, 2> gfl_rhs(const StageModel& stage, const T& delta, const T& omega) {
  return stage.swing_form().rhs(delta, omega);
}

// One stage of the GFL model: states δ (rad, period 2π) and ω (rad/s); the parameters of
// Params (param_table() keys) and the derived values Zeq1, theta1, Zeq2, theta2, Pm, Pe, D.
class GflSystem : public System {
 public:
  GflSystem(const Params& params, const StageModel& stage, const char* stage_label);
  const StageModel& stage() const { return stage_; }
  void rhs(const double* x, double* dx) const override;
  using System::rhs;
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const override;
  // (δ_s, 0) = (θ1 + asin(P_m/P_e), 0); empty when |P_m| ≥ P_e.
  std::optional<Eigen::VectorXd> closed_form_equilibrium() const override;
  std::optional<SwingForm> swing_form() const override { return stage_.swing_form(); }

 private:
  StageModel stage_;
};

// The validated model's three stages and its switching jump ω⁺ = ω⁻ + K_p (U_cq,to − U_cq,from).
FaultScenario gfl_scenario(const GflModel& model);

}  // namespace lyapkit
