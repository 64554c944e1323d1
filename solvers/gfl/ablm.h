// The approximation-based Lyapunov method (paper §IV.B): eq. (5) with its path-dependent
// damping integral replaced by a trajectory-free approximation along the segment from the SEP
// to the state, and the closest-UEP critical level. Both approximations are radical (not
// conservative): the paper finds the CCT about 5% (ray) and 65% (trapezoid) too long.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "lib/gfl/model.h"
#include "solvers/flow/ecct.h"
#include "solvers/gfl/energy.h"
#include "solvers/level/lyapunov_check.h"

namespace lyapkit {

enum class AblmApproximation {
  kRay,        // eq. (7): λ-parametrised segment, integrated in closed form
  kTrapezoid,  // single-step eq. (8): ½ D cos(δ − θ1) ω (δ − δ_s), see SPEC §4
  kNone,       // the damping term dropped: the classical energy function, V̇ = −D' ω²,
               // which is positive wherever D' < 0 (the negative-damping problem, §IV.A)
};

const char* ablm_approximation_name(AblmApproximation approximation);
// The approximation named `word` ("ray", "trapezoid", "none"); throws Error("WHERE: FIELD must
// be ray, trapezoid or none, got 'WORD'") for any other word.
AblmApproximation ablm_approximation(const std::string& word, const char* where, const char* field);

class AblmFunction {
 public:
  // Throws Error if sep_delta is not an equilibrium of the stage.
  AblmFunction(const StageModel& stage, double sep_delta, AblmApproximation approximation);

  // V(x) = ½ω² + potential + damping term, x = (δ − δ_s, ω) in shifted coordinates.
  double value(const Eigen::Vector2d& x) const;
  // The approximated damping term E_d,r or E_d,tr alone, shifted coordinates.
  double damping_term(const Eigen::Vector2d& x) const;
  // V_cr = potential energy at the closest UEP, the smaller of the values at δ_u and δ_u − 2π
  // (δ_u = 2θ1 + π − δ_s); ω = 0 there, so no damping term.
  double critical_level() const;
  // The closest UEP's angle δ_u (absolute, rad) that gives critical_level().
  double closest_uep() const { return uep_; }

 private:
  EnergyFunction energy_;
  double theta1_, d_;
  AblmApproximation approximation_;
  double uep_;
};

// The method at the built-in GFL's post-fault stage (what `lyapkit ablm` reports,
// solvers/gfl/ablm_report.h).
struct AblmResult {
  AblmFunction V;
  AblmApproximation approximation;
  double rf_ohm;
  double c;            // rad²/s², V.critical_level()
  double closest_uep;  // rad, V.closest_uep()
  EcctResult ecct;
  // Every sample of the origin's part of {V < c} where V̇ > 0 (negative damping, §IV.A:
  // lyapunov_violations), and the worst of them (empty when there is none).
  std::vector<LyapunovViolation> violations;
  std::optional<LyapunovViolation> violation;
  // The paper's eCCT (Table II) for a Table VI system at one of its fault resistances.
  std::optional<double> paper_ecct;
  double seconds;
  // Why the estimate is not to be trusted: radical (ray, trapezoid), or not a Lyapunov function
  // (none, the plain energy function).
  const char* warning() const;
};

// The ABLM function of the post-fault stage, its level c, eCCT against the real CCT and where it
// is not a Lyapunov function. Throws Error as ecct for invalid options.
AblmResult ablm(const GflModel& model, AblmApproximation approximation, const EcctOptions& options);

}  // namespace lyapkit
