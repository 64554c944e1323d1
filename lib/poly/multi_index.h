// Multi-indices and the graded monomial order of n-state polynomials: monomials by total
// degree, and within one degree in descending lexicographic order of the exponents
// (x1^d, x1^(d−1) x2, …, xn^d). For n = 2 that is Polynomial2's term order; for the quadratic
// part it is x1², x1x2, …, x1xn, x2², … (the order of φ's coefficients).
#pragma once

#include <cstdint>
#include <vector>

namespace lyapkit {

// Exponents α_1..α_n of the monomial x1^α1 ⋯ xn^αn.
using MultiIndex = std::vector<int>;

inline constexpr int kMaxStates = 16;

int total_degree(const MultiIndex& alpha);

// The monomials of degree 0..max_degree in n variables, indexed within each degree.
class MonomialOrder {
 public:
  // Throws Error unless 1 ≤ n ≤ kMaxStates and 0 ≤ max_degree ≤ 60.
  MonomialOrder(int n, int max_degree);

  int dimension() const { return n_; }
  int max_degree() const { return max_degree_; }
  // Number of monomials of degree d: C(n + d − 1, d).
  int size(int d) const;
  // The k-th monomial of degree d.
  const MultiIndex& monomial(int d, int k) const { return monomials_[d][k]; }
  const std::vector<MultiIndex>& monomials(int d) const { return monomials_[d]; }
  // Position of the monomial with exponents alpha[0..n−1] within its degree (no bounds check
  // beyond LYAPKIT_ASSERT: the caller passes n non-negative exponents of degree ≤ max_degree).
  int index(const int* alpha) const;
  int index(const MultiIndex& alpha) const { return index(alpha.data()); }

 private:
  // C(m + e, e): the number of monomials of degree ≤ e in m variables.
  std::int64_t stars(int m, int e) const { return stars_[m * (max_degree_ + 1) + e]; }
  int n_, max_degree_;
  std::vector<std::int64_t> stars_;
  std::vector<std::vector<MultiIndex>> monomials_;
};

}  // namespace lyapkit
