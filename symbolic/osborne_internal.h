// Osborne balancing of a linearisation A: the diagonal scaling of the states that conditions the
// monomial bases of Zubov's L_m (symbolic/zubov.cpp) and ATRM's B (symbolic/atrm.cpp).
#pragma once

#include <cmath>
#include <vector>

namespace lyapkit::internal {

// s with S A S⁻¹ balanced, (S A S⁻¹)_ij = s_i a_ij / s_j: the off-diagonal norms of row i and
// column i equal (Osborne's iteration, 20 sweeps), s_n = 1. For n = 2, s1/s2 = sqrt(|a21/a12|).
// `a(i, j)` is A's entry.
template <class Entry>
std::vector<double> osborne_scales(int n, const Entry& a) {
  std::vector<double> s(n, 1.0);
  for (int sweep = 0; sweep < 20; ++sweep)
    for (int i = 0; i < n; ++i) {
      double col = 0.0, row = 0.0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        col += std::pow(a(j, i) * s[j] / s[i], 2);
        row += std::pow(a(i, j) * s[i] / s[j], 2);
      }
      if (col > 0.0 && row > 0.0) s[i] *= std::pow(col / row, 0.25);
    }
  for (int i = 0; i < n; ++i) s[i] /= s[n - 1];
  return s;
}

}  // namespace lyapkit::internal
