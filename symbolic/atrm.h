// ATRM coefficient ODE (paper §IV.D, eq. (15)-(16); SPEC §4 "ATRM"): for V(x, t) = Σ p_α(t) x^α
// truncated at degree N, ∂V/∂t = ∇V·F truncated at degree N is the linear ODE dp/dt = B p,
// and its closed-form solution p(t) = e^{Bt} p0 as a finite sum of t^n e^{μt} terms.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "lib/poly/polynomial.h"
#include "symbolic/atrm_matrix.h"
#include "symbolic/block_exponential.h"
#include "symbolic/taylor_system.h"

namespace lyapkit {

// Layout of p: homogeneous degrees m = 2..N in order, inside degree m the coefficient of
// x1^i x2^(m−i) at atrm_index(m, i), i = 0..m (degree-0/1 terms are invariant and left out).
int atrm_index(int m, int i);
// Number of coefficients of degrees 2..N.
int atrm_dimension(int degree);
// p of V's homogeneous parts 2..degree (other terms of V are ignored).
Eigen::VectorXd atrm_pack(const Polynomial2& V, int degree);
// The polynomial of degree `degree` with coefficients p.
Polynomial2 atrm_unpack(const Eigen::VectorXd& p, int degree);

// B with exact CLN rationals from the system's exact Taylor parts, then rounded.
// Throws Error for a degree outside 2..30 or a Taylor order below N − 1.
AtrmMatrix atrm_matrix_exact(const TaylorSystem& system, int degree);
// B built directly in double from the system's double parts (same validation).
AtrmMatrix atrm_matrix_double(const TaylorSystem& system, int degree);

// p(t) = e^{Bt} p0 in closed form (symbolic/block_exponential.h), block m = L_m, whose
// eigenvalues i λ1 + (m−i) λ2 are distinct when λ1 ≠ λ2. Computed in the balanced basis
// x2 = s·u2, s = sqrt(|a21/a12|).
class AtrmSolution {
 public:
  // Throws Error if A has a repeated eigenvalue (L_m not diagonalisable), A is not Hurwitz,
  // or p0 has the wrong size.
  AtrmSolution(const AtrmMatrix& matrix, const Eigen::Matrix2d& A, const Eigen::VectorXd& p0);

  int degree() const { return degree_; }
  Eigen::VectorXd coefficients(double t) const { return closed_.at(t); }  // p(t)
  Polynomial2 polynomial(double t) const;                                 // V(·, p(t))
  int terms() const { return closed_.terms(); }
  int resonances() const { return closed_.resonances(); }  // t^n terms with n ≥ 1
  // Smallest relative gap |μ − ν|/max(1, |μ|) between distinct exponents (near-resonance).
  double min_gap() const { return closed_.min_gap(); }

 private:
  int degree_ = 0;
  BlockExponential closed_;
};

// The lowest Lyapunov function of the linearisation: P of AᵀP + PA = −Q (Q symmetric positive
// definite), returned as V0 = xᵀPx. Throws Error if A is not Hurwitz.
Polynomial2 quadratic_lyapunov(const Eigen::Matrix2d& A, const Eigen::Matrix2d& Q);

}  // namespace lyapkit
