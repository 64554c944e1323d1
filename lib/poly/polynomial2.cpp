#include <fmt/format.h>

#include <algorithm>
#include <cstring>

#include "lib/error.h"
#include "lib/poly/polynomial2_internal.h"
#include "lib/simd_clone.h"

namespace lyapkit {

namespace {

constexpr int kMaxPolynomial2Degree = 1000;

int checked_degree(int degree) {
  if (degree < 0 || degree > kMaxPolynomial2Degree)
    throw Error(fmt::format("Polynomial2: degree must be in [0, {}], got {}", kMaxPolynomial2Degree,
                            degree));
  return degree;
}

}  // namespace

Polynomial2::Polynomial2(int degree)
    : degree_(checked_degree(degree)), c_(static_cast<size_t>((degree + 1) * (degree + 1)), 0.0) {}

size_t Polynomial2::index(int i, int j) const {
  if (i < 0 || j < 0 || i + j > degree_)
    throw Error(fmt::format("Polynomial2: no term x1^{} x2^{} in a polynomial of degree {}", i, j,
                            degree_));
  return static_cast<size_t>(i * (degree_ + 1) + j);
}

double& Polynomial2::at(int i, int j) { return c_[index(i, j)]; }

double Polynomial2::at(int i, int j) const { return c_[index(i, j)]; }

double Polynomial2::value(double x1, double x2) const {
  const int n = degree_ + 1;
  double outer = 0.0;
  for (int i = degree_; i >= 0; --i) {
    const double* row = c_.data() + i * n;
    double inner = 0.0;
    for (int j = degree_ - i; j >= 0; --j) inner = inner * x2 + row[j];
    outer = outer * x1 + inner;
  }
  return outer;
}

Eigen::Vector2d Polynomial2::gradient(double x1, double x2) const {
  return value_and_gradient(x1, x2).second;
}

std::pair<double, Eigen::Vector2d> Polynomial2::value_and_gradient(double x1, double x2) const {
  // Rows p_i(x2) = Σ_j c_ij x2^j by Horner with their derivatives; then V = Horner over i of
  // p_i, ∂V/∂x1 = Horner over i of i·p_i, ∂V/∂x2 = Horner over i of p_i'.
  const int n = degree_ + 1;
  double v = 0.0, g1 = 0.0, g2 = 0.0;
  for (int i = degree_; i >= 0; --i) {
    const double* c = c_.data() + i * n;
    double row = 0.0, drow = 0.0;
    for (int j = degree_ - i; j >= 0; --j) {
      drow = drow * x2 + row;
      row = row * x2 + c[j];
    }
    v = v * x1 + row;
    if (i > 0) g1 = g1 * x1 + i * row;
    g2 = g2 * x1 + drow;
  }
  return {v, {g1, g2}};
}

std::vector<Polynomial2::Term> Polynomial2::terms() const {
  std::vector<Term> out;
  for (int d = 0; d <= degree_; ++d)
    for (int i = d; i >= 0; --i)
      if (at(i, d - i) != 0.0) out.push_back({i, d - i, at(i, d - i)});
  return out;
}

RayPolynomial2::RayPolynomial2(const Polynomial2& p, double u1, double u2)
    : v_(static_cast<size_t>(p.degree() + 1), 0.0), g1_(v_.size(), 0.0), g2_(v_.size(), 0.0) {
  const int n = p.degree();
  std::vector<double> pow1(static_cast<size_t>(n + 1), 1.0), pow2(pow1);
  for (int k = 1; k <= n; ++k) {
    pow1[static_cast<size_t>(k)] = pow1[static_cast<size_t>(k - 1)] * u1;
    pow2[static_cast<size_t>(k)] = pow2[static_cast<size_t>(k - 1)] * u2;
  }
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const double c = p.c_[static_cast<size_t>(i * (n + 1) + j)];
      if (c == 0.0) continue;
      const auto m = static_cast<size_t>(i + j);
      v_[m] += c * pow1[static_cast<size_t>(i)] * pow2[static_cast<size_t>(j)];
      // ∂/∂x1 of c x1^i x2^j at r u is r^(m-1) i c u1^(i-1) u2^j; stored at index m − 1.
      if (i > 0)
        g1_[m - 1] += i * c * pow1[static_cast<size_t>(i - 1)] * pow2[static_cast<size_t>(j)];
      if (j > 0)
        g2_[m - 1] += j * c * pow1[static_cast<size_t>(i)] * pow2[static_cast<size_t>(j - 1)];
    }
}

double RayPolynomial2::value(double r) const {
  double v = 0.0;
  for (size_t m = v_.size(); m-- > 0;) v = v * r + v_[m];
  return v;
}

std::pair<double, Eigen::Vector2d> RayPolynomial2::value_and_gradient(double r) const {
  double v = 0.0, g1 = 0.0, g2 = 0.0;
  for (size_t m = v_.size(); m-- > 0;) {
    v = v * r + v_[m];
    g1 = g1 * r + g1_[m];
    g2 = g2 * r + g2_[m];
  }
  return {v, {g1, g2}};
}

namespace {

// Four doubles: one AVX2 register, two SSE2 ones (GCC's vector extension).
using Lanes = double __attribute__((vector_size(4 * sizeof(double))));
constexpr int kGroups = 4, kRadii = 4 * kGroups;

// acc[p][g] = Horner of coefficients c[p] (low degree first, `size` of them) at the radii x[g]:
// kPolys·kGroups independent chains, the same operations per radius as the one-radius Horner.
template <int kPolys>
__attribute__((always_inline)) inline void horner(const double* const (&c)[kPolys], size_t size,
                                                  const Lanes (&x)[kGroups],
                                                  Lanes (&acc)[kPolys][kGroups]) {
  for (int p = 0; p < kPolys; ++p)
    for (int g = 0; g < kGroups; ++g) acc[p][g] = Lanes{};
  for (size_t m = size; m-- > 0;)
    for (int p = 0; p < kPolys; ++p)
      for (int g = 0; g < kGroups; ++g) acc[p][g] = acc[p][g] * x[g] + c[p][m];
}

}  // namespace

LYAPKIT_SIMD_CLONE void RayPolynomial2::values_and_gradients(int n, const double* r, double* v,
                                                             double* g1, double* g2) const {
  // kRadii radii at a time (the tail repeats the last radius), V with ∂V/∂x1 in one pass and
  // ∂V/∂x2 in a second: 8 and 4 chains, enough to hide the latency without spilling registers.
  for (int k0 = 0; k0 < n; k0 += kRadii) {
    const int width = std::min(kRadii, n - k0);
    double padded[kRadii];
    for (int l = 0; l < kRadii; ++l) padded[l] = r[k0 + std::min(l, width - 1)];
    Lanes x[kGroups];
    std::memcpy(x, padded, sizeof x);
    Lanes first[2][kGroups], second[1][kGroups];
    horner<2>({v_.data(), g1_.data()}, v_.size(), x, first);
    horner<1>({g2_.data()}, v_.size(), x, second);
    double out[3][kRadii];
    std::memcpy(out[0], first[0], sizeof out[0]);
    std::memcpy(out[1], first[1], sizeof out[1]);
    std::memcpy(out[2], second[0], sizeof out[2]);
    for (int l = 0; l < width; ++l) {
      v[k0 + l] = out[0][l];
      g1[k0 + l] = out[1][l];
      g2[k0 + l] = out[2][l];
    }
  }
}

}  // namespace lyapkit
