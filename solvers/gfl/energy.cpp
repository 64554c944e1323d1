#include "solvers/gfl/energy.h"

#include <cmath>

#include "lib/error.h"
#include "symbolic/dynamics.h"

namespace lyapkit {
EnergyFunction::EnergyFunction(const StageModel& stage, double sep_delta)
    : stage_(stage), sep_(sep_delta) {
  require_equilibrium(stage, sep_delta, "energy");
}

double EnergyFunction::potential(double delta) const {
  return -stage_.Pm * (delta - sep_) -
         stage_.Pe * (std::cos(delta - stage_.theta1) - std::cos(sep_ - stage_.theta1));
}

double EnergyFunction::damping(double delta) const {
  return stage_.D * std::cos(delta - stage_.theta1);
}

double EnergyFunction::along_path(const std::vector<Eigen::Vector2d>& path) const {
  if (path.empty()) throw Error("energy: the path has no samples");
  double integral = 0.0;
  for (size_t k = 1; k < path.size(); ++k) {
    const Eigen::Vector2d &a = path[k - 1], &b = path[k];
    integral += 0.5 * (damping(a[0]) * a[1] + damping(b[0]) * b[1]) * (b[0] - a[0]);
  }
  const Eigen::Vector2d& end = path.back();
  return 0.5 * end[1] * end[1] + potential(end[0]) + integral;
}

}  // namespace lyapkit
