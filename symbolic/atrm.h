// ATRM coefficient ODE (paper §IV.D, eq. (15)-(16); SPEC §4 "ATRM") for n states: for
// V(x, t) = Σ p_α(t) x^α truncated at degree N, ∂V/∂t = ∇V·F truncated at degree N is the linear
// ODE dp/dt = B p, block lower-triangular by degree, and its closed-form solution p(t) = e^{Bt} p0
// as a finite sum of t^n e^{μt} terms (symbolic/block_exponential.h).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lib/poly/polynomial.h"
#include "symbolic/block_exponential.h"
#include "symbolic/taylor_system.h"

namespace lyapkit {

inline constexpr int kMinAtrmDegree = 2, kMaxAtrmDegree = 30;

// Layout of p: degrees m = 2..N in order, inside degree m the monomials in the reverse of the
// graded order (x_n^m first, x1^m last; for 2 states the coefficient of x1^i x2^(m−i) at
// offset + i). Degree-0/1 terms are invariant and left out.
class AtrmLayout {
 public:
  // Throws Error as MonomialOrder for n outside 1..kMaxStates, and for a degree outside 2..30.
  AtrmLayout(int n, int degree);
  int dimension() const { return dimension_; }  // number of coefficients of degrees 2..N
  int degree() const { return order_.max_degree(); }
  const MonomialOrder& order() const { return order_; }
  // Position in p of monomial k (graded order) of degree m.
  int index(int m, int k) const { return offsets_[m] + order_.size(m) - 1 - k; }
  // Block sizes of degrees 2..N.
  std::vector<int> blocks() const;
  // p of V's homogeneous parts 2..N (other terms of V are ignored); V must have n variables.
  Eigen::VectorXd pack(const Polynomial& V) const;
  // The polynomial of degree N with coefficients p (p.size() == dimension()).
  Polynomial unpack(const Eigen::VectorXd& p) const;

 private:
  MonomialOrder order_;
  std::vector<int> offsets_;  // offsets_[m]: first position of degree m
  int dimension_ = 0;
};

// One nonzero entry of B, exactly: B(row, col) = value ("p/q").
struct RationalEntry {
  int row, col;
  std::string value;
};

// B of eq. (16): (B p) at degree m = Σ_{j=2}^{m} ∇V_j·F_{m+1−j}, diagonal block m = L_m
// (V_m ↦ ∇V_m·Ax).
struct AtrmMatrix {
  int degree = 0;
  Eigen::MatrixXd B;                 // doubles, rounded from the exact entries
  std::vector<RationalEntry> exact;  // nonzero entries exactly
};

// B with exact CLN rationals, then rounded: column x^α of degree j gets [∇x^α·F]_{≤N}, i.e.
// Σ_i α_i x^(α − e_i) F_k[i] for k = 1..N + 1 − j. Throws Error for a degree outside 2..30 or a
// Taylor order below N − 1.
AtrmMatrix atrm_matrix_exact(const TaylorSystem& system, int degree);

// p(t) = e^{Bt} p0 in closed form, block m = L_m (eigenvalues α·λ over the monomials x^α of
// degree m), in the basis x_j = σ_j u_j that balances A (σ_1 = 1; for 2 states
// σ_2 = sqrt(|a21/a12|)).
class AtrmSolution {
 public:
  // Throws Error if A is not square of the system's size or not Hurwitz, p0 or B has the wrong
  // size, or an L_m has a repeated eigenvalue (BlockExponential).
  AtrmSolution(const AtrmMatrix& matrix, const Eigen::MatrixXd& A, const Eigen::VectorXd& p0);

  const AtrmLayout& layout() const { return layout_; }
  Eigen::VectorXd coefficients(double t) const { return closed_.at(t); }  // p(t)
  Polynomial polynomial(double t) const { return layout_.unpack(closed_.at(t)); }
  int resonances() const { return closed_.resonances(); }  // t^n terms with n ≥ 1

 private:
  AtrmLayout layout_;
  BlockExponential closed_;
};

// V0 = xᵀPx with AᵀP + PA = −Q (lib/system.h lyapunov_matrix), as a polynomial of degree 2.
// Throws Error unless A is square and Hurwitz and Q has its size.
Polynomial quadratic_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace lyapkit
