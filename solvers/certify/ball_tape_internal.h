// Ball arithmetic (Arb) for n-state certified regions (solvers/certify/certify.h): enclosures of
// a Polynomial and its first and second partial derivatives over a box, and a ball evaluation of
// a model file's compiled tape (symbolic/model/expression_tape.h). Internal to solvers/.
#pragma once

#include <vector>

#include "lib/poly/polynomial.h"
#include "solvers/certify/ball_arithmetic_internal.h"
#include "symbolic/model/expression_tape.h"

namespace lyapkit::internal {

// out[0..outputs()) enclose the tape's expressions for every point of the balls in[0..inputs()):
// each Op by its arb_* function. Outside a function's domain (log of a ball reaching 0, sqrt or
// a non-integer power of a negative ball, atan2 across its branch cut) the result is an
// indeterminate ball (NaN or infinite radius), so no bound on it proves anything.
void evaluate(const ExpressionTape& tape, const Ball* in, Ball* out);

// A Polynomial of n ≤ 3 variables with its coefficients as exact balls, and the same for every
// ∂_j and ∂_j∂_k (j ≤ k). Dense in a cube of exponents 0..M per variable (terms of total degree
// ≤ M only).
class BallPolynomial {
 public:
  explicit BallPolynomial(const Polynomial& p);
  // The same polynomial in h = x − m: coefficients of V(m + h), enclosed (Taylor shift), as
  // BallPolynomial2::shifted.
  BallPolynomial shifted(const double* m) const;
  // ∇p(x)·(A x) for the n×n matrix A (row-major doubles, taken as exact): the derivative of p
  // along the linear field, degree M, its coefficients enclosed.
  BallPolynomial along_linear(const double* A) const;

  int dimension() const { return n_; }
  // Enclosures on the box x_d ∈ x[d] (n balls).
  Ball value(const Ball* x) const { return eval(0, x); }
  Ball derivative(int j, const Ball* x) const { return eval(1 + j, x); }
  Ball second(int j, int k, const Ball* x) const { return eval(second_table(j, k), x); }

 private:
  BallPolynomial() = default;
  // A polynomial of the same variables and degree whose table 0 is `values` (indexed as c_[0]),
  // its derivative tables derived.
  BallPolynomial with_values(std::vector<Ball> values) const;
  void derive();  // tables 1.. from table 0
  int second_table(int j, int k) const;
  Ball eval(int table, const Ball* x) const;
  void horner(const std::vector<Ball>& c, int level, int offset, int rem, const Ball* x,
              Ball& out) const;

  int n_ = 0, degree_ = 0;
  std::vector<int> stride_;              // index of x^α: Σ α_d stride_[d]
  std::vector<int> terms_;               // indices of the α with |α| ≤ M
  std::vector<std::vector<int>> alpha_;  // alpha_[t]: the exponents of terms_[t]
  // c_[0]: V; c_[1 + j]: ∂_j V; then ∂_j∂_k for j ≤ k in lexicographic order.
  std::vector<std::vector<Ball>> c_;
  std::vector<int> top_;  // the degree of each table
};

}  // namespace lyapkit::internal
