#include "lib/polynomial.h"

#include "lib/error.h"

namespace lyapkit {

Polynomial2::Polynomial2(int degree)
    : degree_(degree), c_(static_cast<size_t>((degree + 1) * (degree + 1)), 0.0) {
  LYAPKIT_ASSERT(degree >= 0);
}

double& Polynomial2::at(int i, int j) {
  LYAPKIT_ASSERT(i >= 0 && j >= 0 && i + j <= degree_);
  return c_[static_cast<size_t>(i * (degree_ + 1) + j)];
}

double Polynomial2::at(int i, int j) const {
  LYAPKIT_ASSERT(i >= 0 && j >= 0 && i + j <= degree_);
  return c_[static_cast<size_t>(i * (degree_ + 1) + j)];
}

double Polynomial2::value(double x1, double x2) const {
  double outer = 0.0;
  for (int i = degree_; i >= 0; --i) {
    double inner = 0.0;
    for (int j = degree_ - i; j >= 0; --j) inner = inner * x2 + at(i, j);
    outer = outer * x1 + inner;
  }
  return outer;
}

Eigen::Vector2d Polynomial2::gradient(double x1, double x2) const {
  // d/dx1: Horner over i of i*row_i(x2); d/dx2: Horner over i of row_i'(x2).
  double g1 = 0.0, g2 = 0.0;
  for (int i = degree_; i >= 0; --i) {
    double row = 0.0, drow = 0.0;
    for (int j = degree_ - i; j >= 0; --j) {
      drow = drow * x2 + row;
      row = row * x2 + at(i, j);
    }
    if (i > 0) g1 = g1 * x1 + i * row;
    g2 = g2 * x1 + drow;
  }
  return {g1, g2};
}

std::vector<Polynomial2::Term> Polynomial2::terms() const {
  std::vector<Term> out;
  for (int d = 0; d <= degree_; ++d)
    for (int i = d; i >= 0; --i)
      if (at(i, d - i) != 0.0) out.push_back({i, d - i, at(i, d - i)});
  return out;
}

}  // namespace lyapkit
