// Zubov's construction for n states (paper §IV.C, eq. (9)-(12)): the Taylor polynomial V^(M) of
// the solution of ∇V·F = −φ(1 − V), one degree at a time. For 2 states the linear operator of each
// degree is tridiagonal and a fraction-free tridiagonal solve runs (the built-in's kernel); for
// n ≠ 2 a sparse elimination on the homogeneous monomials of the degree.
#pragma once

#include <string>
#include <vector>

#include "lib/poly/polynomial.h"
#include "symbolic/taylor_system.h"

namespace lyapkit {

inline constexpr int kMinZubovDegree = 2, kMaxZubovDegree = 40;

enum class ZubovForm {
  kV,  // eq. (9): ∇V·F = −φ(1 − V)
  kW,  // ∇W·F = −φ, the same V through V = 1 − exp(−W)
};
inline const char* form_name(ZubovForm form) { return form == ZubovForm::kV ? "V" : "W"; }

enum class Arithmetic {
  kExact,   // CLN rationals; doubles only at the end
  kDouble,  // LU per degree
};
inline const char* arithmetic_name(Arithmetic arithmetic) {
  return arithmetic == Arithmetic::kDouble ? "double" : "exact";
}

struct ZubovOptions {
  int degree = 16;                             // M, kMinZubovDegree..kMaxZubovDegree
  Arithmetic arithmetic = Arithmetic::kExact;  // numbers rationalised to kRationalTolerance
  ZubovForm form = ZubovForm::kV;
  // φ's quadratic part: the n(n+1)/2 coefficients of x_i x_j (i ≤ j) in graded order (x1², x1x2,
  // …, x1xn, x2², …), positive definite; empty: default_phi(n). For the built-in GFL (x1 = δ,
  // x2 = ω) the paper's q0 x1² + q1 x1x2 + q2 x2².
  std::vector<double> q;
  // Optional further terms of φ, total degree 3..M (e.g. from a `coefficients` list).
  std::vector<Polynomial::Term> phi_higher;
};

enum class ZubovStatus {
  kOk,
  kIllConditioned,  // double arithmetic: some L_m is close to singular; prefer kExact
};

struct ZubovResult {
  // V^(M) (form kV) or W^(M) (form kW, V = 1 − exp(−W)): degree M, homogeneous parts 2..M,
  // shifted coordinates.
  Polynomial V;
  std::vector<RationalTerm> exact_terms;  // the same coefficients exactly (kExact only)
  ZubovStatus status = ZubovStatus::kOk;
  std::string message;
};

// The default φ: x1² + 0.05 (x2² + … + xn²), i.e. the built-in GFL default q = (1, 0, 0.05)
// (x1 = δ, x2 = ω) with every further state weighted like the second.
std::vector<double> default_phi(int n);

// Whether q (n(n+1)/2 graded coefficients, as ZubovOptions::q) is finite and its quadratic form
// positive definite (a Cholesky factorisation, which does not overflow for huge finite q).
bool phi_positive_definite(const std::vector<double>& q, int n);

// Solves, for m = 2..M, eq. (11)-(12): L_m V_m := ∇V_m·(Ax) = R_m with
//   R_m = −φ_m + Σ_{k=2}^{m−2} φ_{m−k} V_k − Σ_{k=2}^{m−1} ∇V_k·F_{m+1−k}
// (form kW drops the φV sum), so ∇V^(M)·F + φ(1 − V^(M)) has no term of degree ≤ M. Exact:
// rationals (for 2 states the fraction-free tridiagonal solve, else sparse Gaussian elimination);
// double: LU of L_m balanced by a diagonal scaling of the states. Throws Error("zubov: ...") for
// a degree outside 2..40, a q of the wrong size, not finite or not positive definite, a bad φ
// term, a Taylor order below M − 1, A not Hurwitz, or a coefficient of V^(M) that overflows
// double (a φ far too large).
ZubovResult zubov(const TaylorSystem& system, const ZubovOptions& options);

}  // namespace lyapkit
