// A bivariate polynomial with real coefficients, dense up to a total degree, in shifted
// coordinates x1 = δ − δ_s, x2 = ω (SPEC §7 `coefficients`). The numeric type that the
// symbolic layer hands out; evaluation is nested Horner.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace lyapkit {

class Polynomial2 {
 public:
  Polynomial2() = default;
  explicit Polynomial2(int degree);

  int degree() const { return degree_; }
  // Coefficient of x1^i x2^j (i + j ≤ degree).
  double& at(int i, int j);
  double at(int i, int j) const;

  double value(double x1, double x2) const;
  // (∂/∂x1, ∂/∂x2).
  Eigen::Vector2d gradient(double x1, double x2) const;

  // Nonzero terms as (i, j, value), ordered by total degree, then by descending i.
  struct Term {
    int i, j;
    double value;
  };
  std::vector<Term> terms() const;

 private:
  int degree_ = 0;
  std::vector<double> c_;  // c_[i * (degree_ + 1) + j]
};

}  // namespace lyapkit
