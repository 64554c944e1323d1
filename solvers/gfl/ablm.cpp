#include "solvers/gfl/ablm.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/enum_names.h"
#include "lib/gfl/gfl_system.h"
#include "lib/gfl/paper_reference.h"
#include "lib/stopwatch.h"
#include "lib/units.h"

namespace lyapkit {

namespace {

constexpr EnumNames<AblmApproximation, 3> kNames{{{AblmApproximation::kRay, "ray"},
                                                  {AblmApproximation::kTrapezoid, "trapezoid"},
                                                  {AblmApproximation::kNone, "none"}}};

}  // namespace

const char* ablm_approximation_name(AblmApproximation approximation) {
  return enum_name(kNames, approximation);
}

AblmApproximation ablm_approximation(const std::string& word, const char* where,
                                     const char* field) {
  return parse_enum(kNames, word, fmt::format("{}: {}", where, field));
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

namespace {

constexpr const char* kAblmWarning =
    "ABLM is radical (not conservative) per the paper: its estimate may exceed the real CCT";
constexpr const char* kEnergyWarning =
    "the energy function without its damping term is not a Lyapunov function here: "
    "V' = -D cos(delta - theta1) omega^2 > 0 where the damping is negative";

// The paper's eCCT of this approximation at this system, if it is one of Table II's rows.
std::optional<double> paper_ecct(const Params& params, AblmApproximation approximation) {
  const int k = paper::fault_index(params.Rf_ohm);
  if (k < 0 || !paper::is_table_vi(params) || approximation == AblmApproximation::kNone)
    return std::nullopt;
  return (approximation == AblmApproximation::kRay ? paper::kRayCct
                                                   : paper::kTrapezoidCct)[static_cast<size_t>(k)];
}

}  // namespace

const char* AblmResult::warning() const {
  return approximation == AblmApproximation::kNone ? kEnergyWarning : kAblmWarning;
}

AblmResult ablm(const GflModel& model, AblmApproximation approximation,
                const EcctOptions& options) {
  Stopwatch clock;
  const AblmFunction V(model.stage(Stage::kPostFault), model.sep_delta(), approximation);
  const double c = V.critical_level();
  const ScalarField value = [&V](const Vec2& x) { return V.value(x); };
  EcctResult e = ecct(gfl_scenario(model), EcctRegion::level_crossing(value, c), options);
  std::vector<LyapunovViolation> violations =
      lyapunov_violations(value, c, post_fault_field(gfl_scenario(model)));
  std::optional<LyapunovViolation> worst = worst_violation(violations);
  return {V,
          approximation,
          model.params().Rf_ohm,
          c,
          V.closest_uep(),
          std::move(e),
          std::move(violations),
          worst,
          paper_ecct(model.params(), approximation),
          clock.seconds()};
}

}  // namespace lyapkit
