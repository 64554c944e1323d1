// Taylor data of an n-state autonomous system ẋ = F(x) about an equilibrium moved to the origin
// (paper eq. (10)): F = Ax + Σ_{k≥2} F_k, held exactly (rationals) and as doubles. The n-state
// counterpart of TaylorSystem; the input of zubov_n (symbolic/zubov_n.h).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "lib/poly/polynomial_n.h"
#include "symbolic/taylor_options.h"

namespace lyapkit {

// One exact coefficient value·x^alpha, value as text "p/q" (or "p").
struct RationalTermN {
  MultiIndex alpha;
  std::string value;
};

struct TaylorSystemNData;  // the exact parts; symbolic/taylor_n_internal.h
class ExpressionSystem;
class TaylorSystem;  // symbolic/taylor_system.h
struct StageModel;   // lib/gfl/model.h

class TaylorSystemN {
 public:
  // Use the factories below.
  explicit TaylorSystemN(std::shared_ptr<const TaylorSystemNData> data);

  int dimension() const;
  // Highest degree k of the parts F_k kept.
  int order() const;
  // A = ∂F/∂x at the origin.
  Eigen::MatrixXd linear_part() const;
  // Σ_{k=1}^{order} F_k of component i (dx_i/dt): doubles rounded from the exact rationals.
  const PolynomialN& truncated(int component) const;
  // Its nonzero exact coefficients, by degree then graded order.
  std::vector<RationalTermN> exact_terms(int component) const;
  // What system this is (for banners and messages).
  const std::string& description() const;
  // For n = 2, the same system as a TaylorSystem (made once, with the doubles of its parts; its
  // rhs is the Taylor polynomial): the 2-state recursion of symbolic/zubov.h runs on it.
  // Null for n ≠ 2.
  const std::shared_ptr<const TaylorSystem>& two_state() const { return two_state_; }

  const TaylorSystemNData& data() const { return *data_; }

 private:
  std::shared_ptr<const TaylorSystemNData> data_;
  std::vector<PolynomialN> truncated_;
  std::shared_ptr<const TaylorSystem> two_state_;
};

// The same Taylor data as a 2-state TaylorSystem (exact coefficients copied).
TaylorSystemN taylor_n(const TaylorSystem& system);

// Eq. (3) of `stage` about δ_s, from the templated right-hand side gfl_rhs<GiNaC::ex>
// (lib/gfl/gfl_system.h). Coefficients are rationalised to options.rational_tolerance. Throws Error
// if δ_s is not an equilibrium of the stage or the options are out of range.
TaylorSystemN taylor_gfl_n(const StageModel& stage, double sep_delta, const TaylorOptions& options);

// `system` about `point` (an equilibrium), in x − point. Floats are rationalised. Throws Error
// if point has the wrong size, is not an equilibrium (|F_i(point)| > 1e-9), F is not analytic
// or not real there, or the options are out of range.
TaylorSystemN taylor_n(const ExpressionSystem& system, const Eigen::VectorXd& point,
                       const TaylorOptions& options);

}  // namespace lyapkit
