// A bivariate polynomial with real coefficients, dense up to a total degree, in shifted
// coordinates x1 = δ − δ_s, x2 = ω (SPEC §7 `coefficients`). The dense layout of the 2-state
// kernels (the public type is Polynomial, lib/poly/polynomial.h); evaluation is nested Horner.
#pragma once

#include <Eigen/Core>
#include <array>
#include <utility>
#include <vector>

namespace lyapkit {

class Polynomial2 {
 public:
  Polynomial2() = default;
  // Throws Error for a degree outside [0, 1000].
  explicit Polynomial2(int degree);

  int degree() const { return degree_; }
  // Coefficient of x1^i x2^j; throws Error naming the term unless i, j ≥ 0 and i + j ≤ degree.
  double& at(int i, int j);
  double at(int i, int j) const;

  double value(double x1, double x2) const;
  // (∂/∂x1, ∂/∂x2).
  Eigen::Vector2d gradient(double x1, double x2) const;
  // Both in one Horner pass.
  std::pair<double, Eigen::Vector2d> value_and_gradient(double x1, double x2) const;

  // The restriction to the ray r·(u1, u2), r ≥ 0 (see RayPolynomial2).
  class RayPolynomial2 along(double u1, double u2) const;

  // Nonzero terms as (i, j, value), ordered by total degree, then by descending i.
  struct Term {
    int i, j;
    double value;
  };
  std::vector<Term> terms() const;

 private:
  friend class RayPolynomial2;       // reads c_ row by row
  size_t index(int i, int j) const;  // throws Error for a term outside the degree
  int degree_ = 0;
  std::vector<double> c_;  // c_[i * (degree_ + 1) + j]
};

// A Polynomial2 restricted to a ray x = r·u: V(r u) = Σ_m r^m V_m(u) with V_m the degree-m
// part, so value and gradient cost one Horner pass in r each (instead of the full bivariate
// Horner) once the direction is fixed.
class RayPolynomial2 {
 public:
  RayPolynomial2(const Polynomial2& p, double u1, double u2);
  double value(double r) const;
  // V(r u) and ∇V(r u).
  std::pair<double, Eigen::Vector2d> value_and_gradient(double r) const;
  // The same at n radii r[k] into v[k], g1[k], g2[k]: bit-identical to value_and_gradient,
  // vectorised across the radii.
  void values_and_gradients(int n, const double* r, double* v, double* g1, double* g2) const;
  // v[m] = V_m(u), the coefficient of r^m in V(r u).
  const std::vector<double>& coefficients() const { return v_; }

 private:
  std::vector<double> v_, g1_, g2_;  // coefficients of r^m in V, ∂V/∂x1, ∂V/∂x2
};

inline RayPolynomial2 Polynomial2::along(double u1, double u2) const { return {*this, u1, u2}; }

}  // namespace lyapkit
