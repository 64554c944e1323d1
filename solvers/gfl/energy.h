// The energy function of eq. (5) for the GFL model of eq. (3), about a stage's SEP δ_s. Its
// damping term ∫ D' ω dδ is path dependent, and D' = D cos(δ − θ1) turns negative once
// |δ − θ1| > π/2 (paper §IV.A, the negative-damping problem): it is evaluated here along a
// given trajectory only, never as a function of the state.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "lib/gfl/model.h"

namespace lyapkit {

class EnergyFunction {
 public:
  // Throws Error if sep_delta is not an equilibrium of the stage.
  EnergyFunction(const StageModel& stage, double sep_delta);

  double sep_delta() const { return sep_; }
  // −P_m (δ − δ_s) − P_e (cos(δ − θ1) − cos(δ_s − θ1)), rad²/s²; δ absolute, rad.
  double potential(double delta) const;
  // D' = D cos(δ − θ1), 1/s.
  double damping(double delta) const;
  // Eq. (5) at the last sample of `path` (absolute (δ, ω) states, the first one taken as the
  // start of the damping integral), ∫ D' ω dδ by the trapezoid rule over the samples. Along a
  // trajectory of eq. (3) started at the SEP this stays at its initial value ½ω(0)².
  double along_path(const std::vector<Eigen::Vector2d>& path) const;

 private:
  StageModel stage_;
  double sep_;
};

}  // namespace lyapkit
