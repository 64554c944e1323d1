// Taylor data of an n-state autonomous system ẋ = F(x) about an equilibrium moved to the origin
// (paper eq. (10)): F = Ax + Σ_{k≥2} F_k, held exactly (rationals) and as doubles. The n-state
// counterpart of TaylorSystem; the input of zubov (symbolic/zubov.h).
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

  const TaylorSystemNData& data() const { return *data_; }

 private:
  std::shared_ptr<const TaylorSystemNData> data_;
  std::vector<PolynomialN> truncated_;
};

// The same Taylor data as a 2-state TaylorSystem (exact coefficients copied).
TaylorSystemN taylor_n(const TaylorSystem& system);

// Eq. (3) of `stage` about δ_s in closed form: taylor_gfl's exact coefficients
// (symbolic/dynamics.h), copied, so the built-in's Zubov V keeps its bits. Throws Error as
// taylor_gfl.
TaylorSystemN taylor_gfl_n(const StageModel& stage, double sep_delta, const TaylorOptions& options);

// `system` about `point` (an equilibrium), in x − point. Floats are rationalised. Throws Error
// if point has the wrong size, is not an equilibrium (|F_i(point)| > 1e-9), F is not analytic
// or not real there, or the options are out of range.
TaylorSystemN taylor_n(const ExpressionSystem& system, const Eigen::VectorXd& point,
                       const TaylorOptions& options);

}  // namespace lyapkit
