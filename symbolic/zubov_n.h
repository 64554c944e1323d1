// Zubov's construction for n states (paper §IV.C, eq. (9)-(12)): the Taylor polynomial V^(M)
// of the solution of ∇V·F = −φ(1 − V), one degree at a time, by a sparse linear solve on the
// homogeneous monomials of that degree. For n = 2 it gives symbolic/zubov.h's coefficients.
#pragma once

#include <string>
#include <vector>

#include "lib/poly/polynomial_n.h"
#include "symbolic/taylor_n.h"
#include "symbolic/zubov_options.h"

namespace lyapkit {

struct ZubovNOptions : ZubovSettings {
  // φ's quadratic part: the coefficients of x_i x_j (i ≤ j) in graded order (x1², x1x2, …,
  // x1xn, x2², …), n(n+1)/2 numbers, positive definite. For n = 2 that is ZubovOptions::q.
  std::vector<double> q;
  // Optional further terms of φ, total degree 3..M.
  std::vector<PolynomialN::Term> phi_higher;
};

using ZubovNResult = BasicZubovResult<PolynomialN, RationalTermN>;

// Solves, for m = 2..M, eq. (11)-(12): L_m V_m := ∇V_m·(Ax) = R_m with
//   R_m = −φ_m + Σ_{k=2}^{m−2} φ_{m−k} V_k − Σ_{k=2}^{m−1} ∇V_k·F_{m+1−k}
// (form kW drops the φV sum), so ∇V^(M)·F + φ(1 − V^(M)) has no term of degree ≤ M. Exact: sparse
// Gaussian elimination over CLN rationals; double: LU of L_m balanced by a diagonal scaling of
// the states (for n = 2 the 2-state recursion of symbolic/zubov.h, whose L_m is tridiagonal, on
// system.two_state()). Throws Error for a degree outside 2..40, a q of the wrong size, not finite
// or not positive definite, a bad φ term, a Taylor order below M − 1, or A not Hurwitz.
ZubovNResult zubov_n(const TaylorSystemN& system, const ZubovNOptions& options);

}  // namespace lyapkit
