#include "lib/gfl/model.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "lib/units.h"

namespace lyapkit {
namespace {

// p.u.; beyond this the network is at (or numerically near) a series resonance Z_g = −Z_l'
// and the PLL dynamics become arbitrarily stiff. Table VI gives Z_eq1 ≈ 1, Z_eq2 ≈ 0.48.
constexpr double kMaxEquivalentImpedance = 1e3;

}  // namespace

double StageModel::ucq(double delta) const {
  return Zeq1 * Ug * std::sin(theta1 - delta) + Zeq2 * Ic * std::sin(theta2 + phi_I);
}

Eigen::Vector2d StageModel::rhs(const Eigen::Vector2d& x) const {
  const double a = x[0] - theta1;
  return {x[1], Pm - Pe * std::sin(a) - D * std::cos(a) * x[1]};
}

Eigen::Matrix2d StageModel::jacobian(const Eigen::Vector2d& x) const {
  const double a = x[0] - theta1;
  Eigen::Matrix2d j;
  j << 0.0, 1.0, -Pe * std::cos(a) + D * std::sin(a) * x[1], -D * std::cos(a);
  return j;
}

bool StageModel::has_equilibrium() const { return std::abs(Pm) < Pe; }

std::optional<double> StageModel::sep_delta() const {
  if (!has_equilibrium()) return std::nullopt;
  return theta1 + std::asin(Pm / Pe);
}

std::optional<double> StageModel::uep_delta() const {
  if (!has_equilibrium()) return std::nullopt;
  return theta1 + kPi - std::asin(Pm / Pe);
}

StageModel make_stage(const Params& p, Stage stage) {
  using C = std::complex<double>;
  const C zc(p.Rc, p.Xc), zg(p.Rg, p.Xg), zl(p.Rl, p.Xl);
  StageModel s;
  s.Zl_eff = zl;
  if (stage == Stage::kFault) {
    const C rf(ohm_to_pu(p.Rf_ohm), 0.0);
    s.Zl_eff = zl * rf / (zl + rf);
  }
  const C z1 = s.Zl_eff / (zg + s.Zl_eff);
  const C z2 = s.Zl_eff * zg / (s.Zl_eff + zg) + zc;
  s.Zeq1 = std::abs(z1);
  s.theta1 = std::arg(z1);
  s.Zeq2 = std::abs(z2);
  s.theta2 = std::arg(z2);
  s.Ug = p.Ug;
  s.Ic = p.Ic;
  s.phi_I = p.phi_I;
  s.Kp = p.Kp;
  s.Ki = p.Ki;
  s.Pm = p.Ki * s.Zeq2 * p.Ic * std::sin(s.theta2 + p.phi_I);
  s.Pe = p.Ki * s.Zeq1 * p.Ug;
  s.D = p.Kp * s.Zeq1 * p.Ug;
  return s;
}

GflModel::GflModel(const Params& params)
    : params_(params),
      normal_(make_stage(params, Stage::kPreFault)),
      fault_(make_stage(params, Stage::kFault)) {
  params_.validate("model");
  for (const StageModel* s : {&normal_, &fault_})
    if (!(s->Zeq1 > 0 && s->Zeq1 <= kMaxEquivalentImpedance && s->Zeq2 <= kMaxEquivalentImpedance))
      throw Error(fmt::format(
          "model: the {} network is resonant (Z_g + Z_l' = 0 or nearly: Z_eq1 = {:.6g} p.u., "
          "Z_eq2 = {:.6g} p.u., both must be <= {:g} p.u.); check Rg, Xg, Rl, Xl",
          s == &normal_ ? "pre-fault" : "fault", s->Zeq1, s->Zeq2, kMaxEquivalentImpedance));
  // Shortest round-trip digits, so that two different numbers never print alike.
  if (!normal_.has_equilibrium())
    throw Error(fmt::format(
        "model: no equilibrium: |P_m|/P_e = {:.9f} >= 1 (|P_m| = {} rad/s^2, P_e = {} rad/s^2; "
        "the converter current is too large for this grid; reduce Ic or the impedances)",
        std::abs(normal_.Pm) / normal_.Pe, std::abs(normal_.Pm), normal_.Pe));
  sep_ = *normal_.sep_delta();
  uep_ = *normal_.uep_delta();
}

const StageModel& GflModel::stage(Stage stage) const {
  return stage == Stage::kFault ? fault_ : normal_;
}

double GflModel::jump(double delta, double omega, Stage from, Stage to) const {
  return omega + params_.Kp * (stage(to).ucq(delta) - stage(from).ucq(delta));
}

Eigen::Vector2d GflModel::fault_start() const {
  return {sep_, jump(sep_, 0.0, Stage::kPreFault, Stage::kFault)};
}

double scr(const GflModel& model) { return 1.0 / model.stage(Stage::kPreFault).Zeq2; }

}  // namespace lyapkit
