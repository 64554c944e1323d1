// The matrix B of the ATRM coefficient ODE dp/dt = B p (paper §IV.D, eq. (15)-(16)) in any
// dimension, and the bounds of its truncation degree N.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace lyapkit {

inline constexpr int kMinAtrmDegree = 2, kMaxAtrmDegree = 30;

// One nonzero entry of B, exactly: B(row, col) = value ("p/q").
struct RationalEntry {
  int row, col;
  std::string value;
};

// B of eq. (16): (B p) at degree m = Σ_{j=2}^{m} ∇V_j·F_{m+1−j}, block lower-triangular by
// degree, diagonal block m = L_m (V_m ↦ ∇V_m·Ax).
struct AtrmMatrix {
  int degree = 0;
  Eigen::MatrixXd B;                 // doubles (rounded from the exact entries when exact)
  std::vector<RationalEntry> exact;  // nonzero entries exactly (atrm_matrix_exact only)
};

}  // namespace lyapkit
