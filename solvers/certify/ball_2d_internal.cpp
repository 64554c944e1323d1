#include "solvers/certify/ball_2d_internal.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace lyapkit::internal {

BallPolynomial2::BallPolynomial2(const Polynomial2& p) : degree_(p.degree()) {
  c_[0].assign(static_cast<size_t>((degree_ + 1) * (degree_ + 1)), Ball(0.0));
  for (int i = 0; i <= degree_; ++i)
    for (int j = 0; i + j <= degree_; ++j) arb_set_d(at(0, i, j).get(), p.at(i, j));
  derive();
}

BallPolynomial2::BallPolynomial2(int degree, std::vector<Ball> coefficients) : degree_(degree) {
  c_[0] = std::move(coefficients);
  derive();
}

void BallPolynomial2::derive() {
  const size_t size = static_cast<size_t>((degree_ + 1) * (degree_ + 1));
  for (int k = 1; k < 6; ++k) c_[static_cast<size_t>(k)].assign(size, Ball(0.0));
  auto set = [&](int k, int i, int j, const Ball& v, int factor) {
    if (i < 0 || j < 0) return;
    arb_mul_si(at(k, i, j).get(), v.get(), factor, kBallPrecision);
  };
  for (int i = 0; i <= degree_; ++i)
    for (int j = 0; i + j <= degree_; ++j) {
      const Ball& v = at(0, i, j);
      set(1, i - 1, j, v, i);
      set(2, i, j - 1, v, j);
      set(3, i - 2, j, v, i * (i - 1));
      set(4, i - 1, j - 1, v, i * j);
      set(5, i, j - 2, v, j * (j - 1));
    }
}

BallPolynomial2 BallPolynomial2::shifted(double m1, double m2) const {
  BallPolynomial2 s;
  s.degree_ = degree_;
  s.c_[0] = c_[0];
  const int M = degree_;
  const Ball a1(m1), a2(m2);
  // p(x + m) by repeated synthetic division: for r = 0..n−1, for k = n−1 down to r,
  // a_k += m·a_{k+1}; first along x1 for each power of x2, then along x2 for each power of x1.
  for (int j = 0; j <= M; ++j) {
    const int n = M - j;
    for (int r = 0; r < n; ++r)
      for (int k = n - 1; k >= r; --k)
        arb_addmul(s.at(0, k, j).get(), a1.get(), s.at(0, k + 1, j).get(), kBallPrecision);
  }
  for (int i = 0; i <= M; ++i) {
    const int n = M - i;
    for (int r = 0; r < n; ++r)
      for (int k = n - 1; k >= r; --k)
        arb_addmul(s.at(0, i, k).get(), a2.get(), s.at(0, i, k + 1).get(), kBallPrecision);
  }
  s.derive();
  return s;
}

Ball BallPolynomial2::eval(int k, const Ball& x1, const Ball& x2) const {
  const int n = degree_ + 1;
  const std::vector<Ball>& c = c_[static_cast<size_t>(k)];
  const int top = std::max(0, degree_ - (k == 0 ? 0 : k <= 2 ? 1 : 2));  // the table's degree
  Ball acc(0.0), inner;
  for (int i = top; i >= 0; --i) {
    arb_zero(inner.get());
    for (int j = top - i; j >= 0; --j) {
      arb_mul(inner.get(), inner.get(), x2.get(), kBallPrecision);
      arb_add(inner.get(), inner.get(), c[static_cast<size_t>(i * n + j)].get(), kBallPrecision);
    }
    arb_mul(acc.get(), acc.get(), x1.get(), kBallPrecision);
    arb_add(acc.get(), acc.get(), inner.get(), kBallPrecision);
  }
  return acc;
}

std::array<Ball, 2> BallPolynomial2::gradient(const Ball& x1, const Ball& x2) const {
  return {eval(1, x1, x2), eval(2, x1, x2)};
}

std::array<Ball, 3> BallPolynomial2::hessian(const Ball& x1, const Ball& x2) const {
  return {eval(3, x1, x2), eval(4, x1, x2), eval(5, x1, x2)};
}

BallField::BallField(const SwingForm& post, double sep_delta) {
  Pe_ = Ball(post.Pe);
  D_ = Ball(post.D);
  alpha_ = Ball(sep_delta) - Ball(post.theta1);
  sin_cos(alpha_, sin_alpha_, cos_alpha_);
  const Ball defect = Ball(post.Pm) - Pe_ * sin_alpha_;
  pm_defect_ = defect.mag_upper();
}

BallField::Jet BallField::jet(const Ball& x1, const Ball& x2) const {
  Ball s, c;
  sin_cos(x1 + alpha_, s, c);
  Jet j;
  j.f[0] = x2;
  j.f[1] = Pe_ * (sin_alpha_ - s) - D_ * c * x2;
  j.df2[0] = D_ * s * x2 - Pe_ * c;
  j.df2[1] = -(D_ * c);
  return j;
}

std::array<Ball, 2> BallField::linear() const { return {-(Pe_ * cos_alpha_), -(D_ * cos_alpha_)}; }

Ball BallField::remainder_constant() const { return (Pe_ + D_) * Ball(0.5); }

}  // namespace lyapkit::internal
