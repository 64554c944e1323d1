// The vocabulary of Zubov's construction (paper §IV.C, eq. (9)-(12)) in any dimension: the
// degree bounds, the form, the arithmetic, the status and the result's shape.
#pragma once

#include <string>
#include <vector>

namespace lyapkit {

inline constexpr int kMinZubovDegree = 2, kMaxZubovDegree = 40;

enum class ZubovForm {
  kV,  // eq. (9): ∇V·F = −φ(1 − V)
  kW,  // ∇W·F = −φ, the same V through V = 1 − exp(−W)
};
inline const char* form_name(ZubovForm form) { return form == ZubovForm::kV ? "V" : "W"; }

enum class Arithmetic {
  kExact,   // CLN rationals; doubles only at the end
  kDouble,  // Eigen LU per degree
};
inline const char* arithmetic_name(Arithmetic arithmetic) {
  return arithmetic == Arithmetic::kDouble ? "double" : "exact";
}

// The choices of Zubov's construction in any dimension; ZubovOptions (symbolic/zubov.h) and
// ZubovNOptions (symbolic/zubov_n.h) add φ, whose coefficients are laid out per dimension.
struct ZubovSettings {
  int degree = 16;                             // M, kMinZubovDegree..kMaxZubovDegree
  Arithmetic arithmetic = Arithmetic::kExact;  // numbers rationalised to kRationalTolerance
  ZubovForm form = ZubovForm::kV;
};

enum class ZubovStatus {
  kOk,
  kIllConditioned,  // double arithmetic: some L_m is close to singular; prefer kExact
};

// Zubov's output in the polynomial types of its dimension (ZubovResult in symbolic/zubov.h,
// ZubovNResult in symbolic/zubov_n.h).
template <class Poly, class ExactTerm>
struct BasicZubovResult {
  // V^(M) (form kV) or W^(M) (form kW, V = 1 − exp(−W)): degree M, homogeneous parts 2..M,
  // shifted coordinates.
  Poly V;
  std::vector<ExactTerm> exact_terms;  // the same coefficients exactly (kExact only)
  ZubovStatus status = ZubovStatus::kOk;
  std::string message;
};

}  // namespace lyapkit
