// A polynomial in n variables with real coefficients, dense up to a total degree, in the
// graded monomial order of lib/poly/multi_index.h. The numeric type that the symbolic layer hands
// out (lib/poly/polynomial2_internal.h is the 2-state kernels' dense layout); coordinates are
// shifted so the equilibrium is the origin.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

#include "lib/poly/multi_index.h"

namespace lyapkit {

class Polynomial {
 public:
  Polynomial() = default;
  // The zero polynomial of n variables and the given degree; throws Error as MonomialOrder.
  Polynomial(int n, int degree);

  int dimension() const { return order_ ? order_->dimension() : 0; }
  int degree() const { return order_ ? order_->max_degree() : -1; }
  const MonomialOrder& order() const { return *order_; }

  // Coefficient of x^alpha. Throws Error if alpha has the wrong length, a negative exponent
  // or a total degree above degree().
  double& at(const MultiIndex& alpha);
  double at(const MultiIndex& alpha) const;
  // The degree-d homogeneous part, coefficients in graded order (size order().size(d)).
  std::vector<double>& part(int d) { return parts_[d]; }
  const std::vector<double>& part(int d) const { return parts_[d]; }

  // Throw Error unless x.size() equals dimension().
  double value(const Eigen::VectorXd& x) const;
  Eigen::VectorXd gradient(const Eigen::VectorXd& x) const;
  std::pair<double, Eigen::VectorXd> value_and_gradient(const Eigen::VectorXd& x) const;
  // The restriction to the ray r·w, r ≥ 0 (see RayPolynomial).
  class RayPolynomial along(const Eigen::VectorXd& w) const;

  // Nonzero terms by total degree, then graded order.
  struct Term {
    MultiIndex alpha;
    double value;
  };
  std::vector<Term> terms() const;

 private:
  int checked_index(const MultiIndex& alpha) const;
  std::shared_ptr<const MonomialOrder> order_;
  std::vector<std::vector<double>> parts_;  // parts_[d][k]: coefficient of monomial(d, k)
};

// The symmetric Q with xᵀQx = Σ_k q_k x^α_k, α_k the degree-2 monomials of n variables in
// graded order (x1², x1x2, …); Q_jj = q(x_j²), Q_jk = q(x_j x_k)/2. Throws Error unless q has
// n(n+1)/2 numbers.
Eigen::MatrixXd quadratic_form(int n, const std::vector<double>& q);

// A Polynomial restricted to a ray x = r·w: V(r w) = Σ_m r^m V_m(w), V_m the degree-m part,
// so value and gradient cost one Horner pass in r once the direction is fixed.
class RayPolynomial {
 public:
  // Throws Error unless w.size() equals p.dimension().
  RayPolynomial(const Polynomial& p, const Eigen::VectorXd& w);
  double value(double r) const;
  // V(r w) and ∇V(r w).
  std::pair<double, Eigen::VectorXd> value_and_gradient(double r) const;
  // v[m] = V_m(w), the coefficient of r^m in V(r w).
  const std::vector<double>& coefficients() const { return v_; }

 private:
  std::vector<double> v_;           // v_[m] = V_m(w)
  std::vector<Eigen::VectorXd> g_;  // g_[m] = ∇V_(m+1)(w), the coefficient of r^m in ∇V(r w)
};

inline RayPolynomial Polynomial::along(const Eigen::VectorXd& w) const { return {*this, w}; }

}  // namespace lyapkit
