// Taylor data of an n-state autonomous system ẋ = F(x) about an equilibrium moved to the origin
// (paper eq. (10)): F = Ax + Σ_{k≥2} F_k, held exactly (rationals) and as doubles. The input of
// zubov (symbolic/zubov.h) and ATRM (symbolic/atrm.h); the built-in GFL's closed form is
// taylor_gfl (symbolic/dynamics.h).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "lib/poly/polynomial.h"
#include "symbolic/taylor_options.h"

namespace lyapkit {

// One exact coefficient value·x^alpha, value as text "p/q" (or "p").
struct RationalTerm {
  MultiIndex alpha;
  std::string value;
};

struct TaylorSystemData;  // the exact parts; symbolic/taylor_system_internal.h
class ExpressionSystem;

class TaylorSystem {
 public:
  // Use the factories (below and in symbolic/dynamics.h).
  explicit TaylorSystem(std::shared_ptr<const TaylorSystemData> data);

  int dimension() const;
  // Highest degree k of the parts F_k kept.
  int order() const;
  // A = ∂F/∂x at the origin.
  Eigen::MatrixXd linear_part() const;
  // Σ_{k=1}^{order} F_k of component i (dx_i/dt): doubles rounded from the exact rationals.
  const Polynomial& truncated(int component) const;
  // Its nonzero exact coefficients, by degree then graded order.
  std::vector<RationalTerm> exact_terms(int component) const;
  // What system this is (for banners and messages).
  const std::string& description() const;

  const TaylorSystemData& data() const { return *data_; }

 private:
  std::shared_ptr<const TaylorSystemData> data_;
  std::vector<Polynomial> truncated_;
};

// `system` about `point` (an equilibrium), in x − point. Floats are rationalised. Throws Error
// if point has the wrong size, is not an equilibrium (|F_i(point)| > 1e-9), F is not analytic
// or not real there, or the options are out of range.
TaylorSystem taylor_about(const ExpressionSystem& system, const Eigen::VectorXd& point,
                          const TaylorOptions& options);

}  // namespace lyapkit
