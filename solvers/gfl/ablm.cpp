#include "solvers/gfl/ablm.h"

#include <cmath>

#include "lib/enum_names.h"
#include "lib/units.h"

namespace lyapkit {

const char* ablm_approximation_name(AblmApproximation approximation) {
  static constexpr EnumNames<AblmApproximation, 3> kNames{
      {{AblmApproximation::kRay, "ray"},
       {AblmApproximation::kTrapezoid, "trapezoid"},
       {AblmApproximation::kNone, "none"}}};
  return enum_name(kNames, approximation);
}

AblmFunction::AblmFunction(const StageModel& stage, double sep_delta,
                           AblmApproximation approximation)
    : energy_(stage, sep_delta), theta1_(stage.theta1), d_(stage.D), approximation_(approximation) {
  const double uep = 2.0 * stage.theta1 + kPi - sep_delta;
  uep_ = energy_.potential(uep) <= energy_.potential(uep - 2.0 * kPi) ? uep : uep - 2.0 * kPi;
}

double AblmFunction::damping_term(const Eigen::Vector2d& x) const {
  const double dd = x[0], omega = x[1];
  const double delta = energy_.sep_delta() + dd;
  if (approximation_ == AblmApproximation::kNone) return 0.0;
  if (approximation_ == AblmApproximation::kTrapezoid)
    return 0.5 * d_ * std::cos(delta - theta1_) * omega * dd;
  // Eq. (7): D ω sin(δ − θ1) + D [cos(δ − θ1) − cos(δ_s − θ1)] ω / (δ − δ_s), the quotient
  // written as −sin(δ_s − θ1 + Δ/2) sin(Δ/2)/(Δ/2) so that it stays accurate as Δ → 0.
  const double half = 0.5 * dd;
  const double sinc = half == 0.0 ? 1.0 : std::sin(half) / half;
  const double quotient = -std::sin(energy_.sep_delta() - theta1_ + half) * sinc;
  return d_ * omega * (std::sin(delta - theta1_) + quotient);
}

double AblmFunction::value(const Eigen::Vector2d& x) const {
  return 0.5 * x[1] * x[1] + energy_.potential(energy_.sep_delta() + x[0]) + damping_term(x);
}

double AblmFunction::critical_level() const { return energy_.potential(uep_); }

}  // namespace lyapkit
