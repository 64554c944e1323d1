// Zubov's construction (paper §IV.C, eq. (9)-(12)): the Taylor polynomial V^(M) of the
// solution of ∇V·F = −φ(1 − V), degree by degree from the Taylor parts of F.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "lib/poly/polynomial.h"
#include "symbolic/taylor_system.h"
#include "symbolic/zubov_options.h"

namespace lyapkit {

struct ZubovOptions : ZubovSettings {
  // φ = q0 x1² + q1 x1x2 + q2 x2² + phi_higher; the quadratic part must be positive definite.
  std::array<double, 3> q = {1.0, 0.0, 0.05};
  // Optional further terms of φ (i + j in 3..M), e.g. from a `coefficients` list.
  std::vector<Polynomial2::Term> phi_higher;
};
using ZubovResult = BasicZubovResult<Polynomial2, RationalTerm>;

// Whether q0 x1² + q1 x1x2 + q2 x2² is positive definite with finite q (q0 > 0 and
// 4 q0 q2 > q1², evaluated without overflow).
bool phi_positive_definite(const std::array<double, 3>& q);

// Solves, for m = 2..M, eq. (11)-(12): L_m V_m := ∇V_m·(Ax) = R_m with
//   R_m = −φ_m + Σ_{k=2}^{m−2} φ_{m−k} V_k − Σ_{k=2}^{m−1} ∇V_k·F_{m+1−k}
// (form kW drops the φV sum), so ∇V^(M)·F + φ(1 − V^(M)) has no term of degree ≤ M.
// Throws Error for a degree outside 2..40, φ not positive definite or a bad φ term, a Taylor
// order below M − 1, A not Hurwitz, or a coefficient of V^(M) that overflows double (a φ
// far too large).
ZubovResult zubov(const TaylorSystem& system, const ZubovOptions& options);

}  // namespace lyapkit
