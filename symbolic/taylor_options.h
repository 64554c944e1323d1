// The options of a Taylor expansion about an equilibrium (paper eq. (10)), for any dimension.
#pragma once

namespace lyapkit {

// Numeric parameters (P_m, P_e cos(δ_s − θ1), floats in a formula, φ's q) enter the exact
// arithmetic as the first continued-fraction convergent within this relative distance of the
// double: exact binary doubles would carry denominators of thousands of digits.
inline constexpr double kRationalTolerance = 1e-15;

inline constexpr int kMaxTaylorOrder = 60;

struct TaylorOptions {
  int order = 15;  // highest degree kept, 1..kMaxTaylorOrder; Zubov degree M needs M − 1
  double rational_tolerance = kRationalTolerance;  // see kRationalTolerance
};

}  // namespace lyapkit
