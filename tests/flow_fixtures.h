// Test fixtures of the flow API (solvers/flow/integrator.h, classify.h, cct.h, ecct.h): a System of
// a 2-state vector field written as a lambda, and the built-in GFL model's post-fault fate and
// level-crossing region.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <utility>

#include "lib/gfl/gfl_system.h"
#include "lib/poly/polynomial2_internal.h"
#include "lib/system.h"
#include "solvers/flow/classify.h"
#include "solvers/flow/ecct.h"

namespace lyapkit::test {

// dx/dt = f(x) on states x1, x2; the Jacobian by central differences.
class FieldSystem : public System {
 public:
  explicit FieldSystem(std::function<Eigen::Vector2d(const Eigen::Vector2d&)> f)
      : System("field", {{"x1", "", std::nullopt}, {"x2", "", std::nullopt}}, {}, {}),
        f_(std::move(f)) {}
  void rhs(const double* x, double* dx) const override {
    const Eigen::Vector2d d = f_(Eigen::Vector2d(x[0], x[1]));
    dx[0] = d[0];
    dx[1] = d[1];
  }
  using System::rhs;
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const override {
    constexpr double h = 1e-7;
    Eigen::MatrixXd j(2, 2);
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[k] = h;
      j.col(k) = (f_(Eigen::Vector2d(x) + e) - f_(Eigen::Vector2d(x) - e)) / (2 * h);
    }
    return j;
  }

 private:
  std::function<Eigen::Vector2d(const Eigen::Vector2d&)> f_;
};

// classify of the model's post-fault stage from x (absolute δ, ω) against its SEP.
inline Outcome classify_post_fault(const GflModel& model, const Eigen::Vector2d& x,
                                   const ClassifyOptions& options = {}) {
  const FaultScenario s = gfl_scenario(model);
  return classify(s.stage(Stage::kPostFault), s.post_fault_equilibrium(), x, options);
}

// The level crossing V = c of a 2-state polynomial in shifted coordinates.
inline EcctRegion level_region(const Polynomial2& V, double c) {
  return EcctRegion::level_crossing([&V](const Eigen::Vector2d& e) { return V.value(e[0], e[1]); },
                                    c);
}

}  // namespace lyapkit::test
