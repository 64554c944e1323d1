// Taylor data of a 2-state autonomous system ẋ = F(x) about an equilibrium at the origin
// (paper eq. (10)): F = Ax + Σ_{k≥2} F_k with homogeneous parts F_k, held both exactly (as
// rationals) and as doubles. Built by the factories of symbolic/dynamics.h.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "lib/poly/polynomial.h"
#include "symbolic/taylor_options.h"

namespace lyapkit {

// One exact coefficient value·x1^i x2^j, value as text "p/q" (or "p").
struct RationalTerm {
  int i, j;
  std::string value;
};

struct TaylorSystemData;  // the exact parts; defined in symbolic/taylor_system_internal.h

class TaylorSystem {
 public:
  // Use the factories in symbolic/dynamics.h.
  explicit TaylorSystem(std::shared_ptr<const TaylorSystemData> data);

  // Highest degree k of the parts F_k kept.
  int order() const;
  // A = ∂F/∂x at the origin.
  Eigen::Matrix2d linear_part() const;
  // F_k of component n (0: dx1/dt, 1: dx2/dt), k = 1..order, as a Polynomial2 of degree k whose
  // terms all have degree k. Doubles rounded from the exact rationals.
  const Polynomial2& part(int component, int k) const;
  // Σ_{k=1}^{order} F_k of component n: the Taylor polynomial of degree order.
  Polynomial2 truncated(int component) const;
  // The nonzero exact coefficients of truncated(component), by degree then descending i.
  std::vector<RationalTerm> exact_terms(int component) const;
  // The untruncated right-hand side F(x), shifted coordinates.
  Eigen::Vector2d rhs(const Eigen::Vector2d& x) const;
  // What system this is, with its parameters (for banners and messages).
  const std::string& description() const;

  const TaylorSystemData& data() const { return *data_; }

 private:
  std::shared_ptr<const TaylorSystemData> data_;
  std::array<std::vector<Polynomial2>, 2> parts_;  // parts_[n][k − 1] = F_k of component n
};

}  // namespace lyapkit
