#include "symbolic/atrm.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "lib/error.h"
#include "symbolic/rational_internal.h"
#include "symbolic/taylor_system_internal.h"

namespace lyapkit {
namespace {

using Rational = cln::cl_RA;

void validate(const TaylorSystem& system, int degree, const char* where) {
  if (degree < kMinAtrmDegree || degree > kMaxAtrmDegree)
    throw Error(fmt::format("{}: degree must be {}..{}, got {}", where, kMinAtrmDegree,
                            kMaxAtrmDegree, degree));
  if (system.order() < degree - 1)
    throw Error(fmt::format("{}: degree {} needs Taylor order >= {}, the system has {}", where,
                            degree, degree - 1, system.order()));
}

template <class S>
S coefficient(const TaylorSystem& system, int n, int k, int a) {
  if constexpr (std::is_same_v<S, Rational>) {
    return system.data().parts[n][k][a];
  } else {
    return system.part(n, k).at(a, k - a);
  }
}

// Dense B in scalar S: column (j, l) is the image of x1^l x2^(j−l) under V ↦ [∇V·F]_{≤N}.
template <class S>
std::vector<std::vector<S>> build(const TaylorSystem& system, int degree) {
  const int n = atrm_dimension(degree);
  std::vector<std::vector<S>> b(n, std::vector<S>(n, S(0)));
  for (int j = 2; j <= degree; ++j)
    for (int l = 0; l <= j; ++l) {
      const int col = atrm_index(j, l);
      for (int m = j; m <= degree; ++m) {
        const int k = m + 1 - j;  // degree of the F part that lifts degree j to m
        for (int a = 0; a <= k; ++a) {
          // ∂/∂x1 (l x1^(l−1) x2^(j−l)) · F_k[0] term x1^a x2^(k−a) → x1^(l−1+a)
          const S f0 = coefficient<S>(system, 0, k, a), f1 = coefficient<S>(system, 1, k, a);
          if (l > 0)
            b[atrm_index(m, l - 1 + a)][col] = b[atrm_index(m, l - 1 + a)][col] + S(l) * f0;
          if (j - l > 0)
            b[atrm_index(m, l + a)][col] = b[atrm_index(m, l + a)][col] + S(j - l) * f1;
        }
      }
    }
  return b;
}

}  // namespace

int atrm_index(int m, int i) { return (m - 2) * (m + 3) / 2 + i; }
int atrm_dimension(int degree) { return atrm_index(degree + 1, 0); }

Eigen::VectorXd atrm_pack(const Polynomial2& V, int degree) {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(atrm_dimension(degree));
  for (int m = 2; m <= std::min(degree, V.degree()); ++m)
    for (int i = 0; i <= m; ++i) p[atrm_index(m, i)] = V.at(i, m - i);
  return p;
}

Polynomial2 atrm_unpack(const Eigen::VectorXd& p, int degree) {
  LYAPKIT_ASSERT(p.size() == atrm_dimension(degree));
  Polynomial2 V(degree);
  for (int m = 2; m <= degree; ++m)
    for (int i = 0; i <= m; ++i) V.at(i, m - i) = p[atrm_index(m, i)];
  return V;
}

AtrmMatrix atrm_matrix_exact(const TaylorSystem& system, int degree) {
  validate(system, degree, "atrm_matrix_exact");
  const auto b = build<Rational>(system, degree);
  AtrmMatrix out;
  out.degree = degree;
  const int n = atrm_dimension(degree);
  out.B = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if (!cln::zerop(b[r][c])) {
        out.B(r, c) = internal::to_double(b[r][c]);
        out.exact.push_back({r, c, internal::to_string(b[r][c])});
      }
  return out;
}

AtrmMatrix atrm_matrix_double(const TaylorSystem& system, int degree) {
  validate(system, degree, "atrm_matrix_double");
  const auto b = build<double>(system, degree);
  AtrmMatrix out;
  out.degree = degree;
  const int n = atrm_dimension(degree);
  out.B.resize(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) out.B(r, c) = b[r][c];
  return out;
}

AtrmSolution::AtrmSolution(const AtrmMatrix& matrix, const Eigen::Matrix2d& A,
                           const Eigen::VectorXd& p0)
    : degree_(matrix.degree) {
  const int n = atrm_dimension(degree_);
  if (matrix.B.rows() != n || matrix.B.cols() != n || p0.size() != n)
    throw Error(fmt::format("atrm: p0 and B must have size {} for degree {}, got {} and {}x{}", n,
                            degree_, p0.size(), matrix.B.rows(), matrix.B.cols()));
  if (!(A.trace() < 0 && A.determinant() > 0))
    throw Error(
        "atrm: the linearisation A is not Hurwitz; the origin must be asymptotically stable");
  // Balanced coefficients q = T p, T = diag(s^(m−i)) for x1^i x2^(m−i) (x2 = s u2).
  const double s = A(0, 1) != 0.0 && A(1, 0) != 0.0 ? std::sqrt(std::abs(A(1, 0) / A(0, 1))) : 1.0;
  Eigen::VectorXd scale(n);
  std::vector<int> blocks;
  for (int m = 2; m <= degree_; ++m) {
    blocks.push_back(m + 1);
    for (int i = 0; i <= m; ++i) scale[atrm_index(m, i)] = std::pow(s, m - i);
  }
  closed_ = BlockExponential(matrix.B, blocks, scale, p0);
}

Polynomial2 AtrmSolution::polynomial(double t) const {
  return atrm_unpack(coefficients(t), degree_);
}

Polynomial2 quadratic_lyapunov(const Eigen::Matrix2d& A, const Eigen::Matrix2d& Q) {
  if (!(A.trace() < 0 && A.determinant() > 0))
    throw Error("quadratic_lyapunov: A is not Hurwitz, AᵀP + PA = −Q has no positive solution");
  // vec(AᵀP + PA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P).
  Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
  const Eigen::Matrix2d At = A.transpose(), I = Eigen::Matrix2d::Identity();
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      K.block<2, 2>(2 * a, 2 * b) += I(a, b) * At;
      K.block<2, 2>(2 * a, 2 * b) += At(a, b) * I;
    }
  const Eigen::Vector4d vq(Q(0, 0), Q(1, 0), Q(0, 1), Q(1, 1));
  const Eigen::Vector4d vp = K.fullPivLu().solve(-vq);
  Eigen::Matrix2d P;
  P << vp[0], vp[2], vp[1], vp[3];
  P = 0.5 * (P + P.transpose());
  Polynomial2 V(2);
  V.at(2, 0) = P(0, 0);
  V.at(1, 1) = 2 * P(0, 1);
  V.at(0, 2) = P(1, 1);
  return V;
}

}  // namespace lyapkit
