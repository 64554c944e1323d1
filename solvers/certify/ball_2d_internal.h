// Ball arithmetic (Arb) for the 2-state prover (solvers/certify/certify.h): enclosures of a
// Polynomial2 and its first and second partial derivatives over a box, and of the post-fault vector
// field of SPEC §1 eq. (3) with rigorous sin/cos. Internal to solvers/.
#pragma once

#include <array>
#include <vector>

#include "lib/poly/polynomial2_internal.h"
#include "lib/system.h"
#include "solvers/certify/ball_arithmetic_internal.h"

namespace lyapkit::internal {

// A Polynomial2 with its coefficients as exact balls, and the same for ∂1, ∂2, ∂11, ∂12, ∂22.
class BallPolynomial2 {
 public:
  explicit BallPolynomial2(const Polynomial2& p);
  // The polynomial of degree `degree` with the coefficients of coefficients().
  BallPolynomial2(int degree, std::vector<Ball> coefficients);
  // c[i * (degree + 1) + j]: the coefficient of x1^i x2^j (zero for i + j > degree).
  const std::vector<Ball>& coefficients() const { return c_[0]; }
  int degree() const { return degree_; }
  // The same polynomial in h = x − (m1, m2): coefficients of V(m + h), enclosed (Taylor shift).
  // Evaluated on small boxes around m it avoids the cancellation of the monomial basis far from
  // the origin.
  BallPolynomial2 shifted(double m1, double m2) const;

  // Enclosures of V and its derivatives on the box x1 ∈ X1, x2 ∈ X2.
  Ball value(const Ball& x1, const Ball& x2) const { return eval(0, x1, x2); }
  std::array<Ball, 2> gradient(const Ball& x1, const Ball& x2) const;
  // {∂11, ∂12, ∂22}.
  std::array<Ball, 3> hessian(const Ball& x1, const Ball& x2) const;

 private:
  BallPolynomial2() = default;
  void derive();  // tables 1..5 from table 0
  // Nested Horner of table k (0: V, 1: ∂1, 2: ∂2, 3: ∂11, 4: ∂12, 5: ∂22).
  Ball eval(int k, const Ball& x1, const Ball& x2) const;
  Ball& at(int k, int i, int j) {
    return c_[static_cast<size_t>(k)][static_cast<size_t>(i * (degree_ + 1) + j)];
  }
  int degree_ = 0;
  std::array<std::vector<Ball>, 6> c_;  // c_[k][i * (degree_ + 1) + j]: coefficient of x1^i x2^j
};

// The post-fault stage of eq. (3) in shifted coordinates, with its equilibrium exactly at the
// origin: f1 = x2, f2 = P_e (sin α − sin(x1 + α)) − D cos(x1 + α) x2, α = δ_s − θ1. It equals
// the model's f2 = P_m − P_e sin(x1 + α) − D cos(x1 + α) x2 once P_m = P_e sin α; the double
// P_m differs from that by pm_defect().
class BallField {
 public:
  // `post`: the post-fault stage's swing form; sep_delta: its SEP's δ_s (as a double).
  BallField(const SwingForm& post, double sep_delta);

  struct Jet {
    std::array<Ball, 2> f;    // (f1, f2)
    std::array<Ball, 2> df2;  // (∂f2/∂x1, ∂f2/∂x2); ∂f1 = (0, 1)
  };
  Jet jet(const Ball& x1, const Ball& x2) const;
  // A = ∂f/∂x at the origin: {a21, a22} (a11 = 0, a12 = 1).
  std::array<Ball, 2> linear() const;
  // K with |f(x) − A x| ≤ K |x|² everywhere: |sin(α + h) − sin α − h cos α| ≤ h²/2 and
  // |cos(α + h) − cos α| ≤ |h| give K = (P_e + D)/2.
  Ball remainder_constant() const;
  // An upper bound of |P_m − P_e sin α|, rad/s².
  double pm_defect() const { return pm_defect_; }

 private:
  Ball Pe_, D_, alpha_, sin_alpha_, cos_alpha_;
  double pm_defect_ = 0;
};

}  // namespace lyapkit::internal
