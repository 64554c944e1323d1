// p(t) = e^{Bt} p0 in closed form for a block lower-triangular B whose diagonal blocks are
// diagonalisable with distinct eigenvalues: a finite sum Re Σ_k t^{n_k} e^{μ_k t} c_k, found block
// by block (variation of constants in the eigenbasis of each diagonal block). An eigenvalue that
// coincides with one of an earlier block (a resonance: a Jordan chain across blocks) gets
// t^n e^{μt} terms instead of a division by zero. The closed form of the ATRM coefficient ODE
// (paper eq. (16)), symbolic/atrm.h.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace lyapkit {

class BlockExponential {
 public:
  BlockExponential() = default;
  // B and p0 in the layout of `blocks` (consecutive, block k of size blocks[k] starting where
  // block k − 1 ends; block k is the ATRM degree k + 2 in messages), solved in the basis
  // q = scale ∘ p (a balancing of the states). Throws Error if a diagonal block has a repeated
  // eigenvalue (numerically non-diagonalisable) or its eigen-decomposition fails; sizes are the
  // caller's to check.
  BlockExponential(const Eigen::MatrixXd& B, const std::vector<int>& blocks,
                   const Eigen::VectorXd& scale, const Eigen::VectorXd& p0);

  Eigen::VectorXd at(double t) const;  // p(t)
  int resonances() const { return resonances_; }  // t^n terms with n ≥ 1
  // Smallest relative gap |μ − ν|/max(1, |μ|) between distinct exponents (near-resonance).
  double min_gap() const { return min_gap_; }

 private:
  struct Term {
    int exponent;  // index into exponents_
    int power;     // n of t^n
    Eigen::VectorXcd c;
  };
  std::vector<std::complex<double>> exponents_;
  std::vector<Term> terms_;
  Eigen::VectorXd unscale_;  // p = unscale_ ∘ q
  int resonances_ = 0;
  double min_gap_ = 1.0;
};

}  // namespace lyapkit
