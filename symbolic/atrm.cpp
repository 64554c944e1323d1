#include "symbolic/atrm.h"

#include <fmt/format.h>

#include <cmath>

#include "lib/error.h"
#include "lib/system.h"
#include "symbolic/osborne_internal.h"
#include "symbolic/rational_internal.h"
#include "symbolic/taylor_system_internal.h"

namespace lyapkit {
namespace {

using Rational = cln::cl_RA;

int checked_degree(int degree, const char* where) {
  if (degree < kMinAtrmDegree || degree > kMaxAtrmDegree)
    throw Error(fmt::format("{}: degree must be {}..{}, got {}", where, kMinAtrmDegree,
                            kMaxAtrmDegree, degree));
  return degree;
}

}  // namespace

AtrmLayout::AtrmLayout(int n, int degree) : order_(n, checked_degree(degree, "atrm")) {
  offsets_.assign(degree + 2, 0);
  for (int m = 2; m <= degree; ++m) offsets_[m + 1] = offsets_[m] + order_.size(m);
  dimension_ = offsets_[degree + 1];
}

std::vector<int> AtrmLayout::blocks() const {
  std::vector<int> sizes;
  for (int m = 2; m <= degree(); ++m) sizes.push_back(order_.size(m));
  return sizes;
}

Eigen::VectorXd AtrmLayout::pack(const Polynomial& V) const {
  if (V.dimension() != order_.dimension())
    throw Error(
        fmt::format("atrm: V has {} variables, the layout {}", V.dimension(), order_.dimension()));
  Eigen::VectorXd p = Eigen::VectorXd::Zero(dimension_);
  for (int m = 2; m <= std::min(degree(), V.degree()); ++m)
    for (int k = 0; k < order_.size(m); ++k) p[index(m, k)] = V.part(m)[k];
  return p;
}

Polynomial AtrmLayout::unpack(const Eigen::VectorXd& p) const {
  LYAPKIT_ASSERT(p.size() == dimension_);
  Polynomial V(order_.dimension(), degree());
  for (int m = 2; m <= degree(); ++m)
    for (int k = 0; k < order_.size(m); ++k) V.part(m)[k] = p[index(m, k)];
  return V;
}

AtrmMatrix atrm_matrix_exact(const TaylorSystem& system, int degree) {
  checked_degree(degree, "atrm_matrix_exact");
  if (system.order() < degree - 1)
    throw Error(
        fmt::format("atrm_matrix_exact: degree {} needs Taylor order >= {}, the system has {}",
                    degree, degree - 1, system.order()));
  const int n = system.dimension();
  const AtrmLayout layout(n, degree);
  const MonomialOrder& order = layout.order();
  const auto& parts = system.data().parts;  // parts[i][k][b]: x^β_b of F_k[i]
  const MonomialOrder& f_order = *system.data().order;
  const int size = layout.dimension();
  std::vector<std::vector<Rational>> b(size, std::vector<Rational>(size, Rational(0)));
  int target[kMaxStates];
  for (int j = 2; j <= degree; ++j)
    for (int l = 0; l < order.size(j); ++l) {
      const MultiIndex& alpha = order.monomial(j, l);
      const int col = layout.index(j, l);
      for (int i = 0; i < n; ++i) {
        if (alpha[i] == 0) continue;
        for (int k = 1; k <= degree + 1 - j; ++k)  // F_k lifts degree j to j − 1 + k
          for (int t = 0; t < f_order.size(k); ++t) {
            const Rational& f = parts[i][k][t];
            if (cln::zerop(f)) continue;
            const MultiIndex& beta = f_order.monomial(k, t);
            for (int s = 0; s < n; ++s) target[s] = alpha[s] + beta[s] - (s == i ? 1 : 0);
            const int row = layout.index(j - 1 + k, order.index(target));
            b[row][col] = b[row][col] + Rational(alpha[i]) * f;
          }
      }
    }
  AtrmMatrix out;
  out.degree = degree;
  out.B = Eigen::MatrixXd::Zero(size, size);
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c)
      if (!cln::zerop(b[r][c])) {
        out.B(r, c) = internal::to_double(b[r][c]);
        out.exact.push_back({r, c, internal::to_string(b[r][c])});
      }
  return out;
}

AtrmSolution::AtrmSolution(const AtrmMatrix& matrix, const Eigen::MatrixXd& A,
                           const Eigen::VectorXd& p0)
    : layout_(static_cast<int>(A.rows()), matrix.degree) {
  const int size = layout_.dimension();
  if (A.rows() != A.cols())
    throw Error(fmt::format("atrm: A must be square, got {}x{}", A.rows(), A.cols()));
  if (matrix.B.rows() != size || matrix.B.cols() != size || p0.size() != size)
    throw Error(fmt::format(
        "atrm: p0 and B must have size {} for {} states and degree {}, got {} and {}x{}", size,
        A.rows(), matrix.degree, p0.size(), matrix.B.rows(), matrix.B.cols()));
  if (!is_hurwitz(A))
    throw Error(
        fmt::format("atrm: the linearisation A is not Hurwitz (eigenvalues {}); the origin must be "
                    "asymptotically stable",
                    eigenvalues_text(A)));
  // σ_j = s_1/s_j: u̇ = Σ⁻¹AΣ u is the balanced S A S⁻¹.
  const std::vector<double> s =
      internal::osborne_scales(static_cast<int>(A.rows()), [&](int i, int j) { return A(i, j); });
  const MonomialOrder& order = layout_.order();
  Eigen::VectorXd scale(size);
  for (int m = 2; m <= layout_.degree(); ++m)
    for (int k = 0; k < order.size(m); ++k) {
      const MultiIndex& alpha = order.monomial(m, k);
      double q = 1.0;
      for (size_t j = 0; j < alpha.size(); ++j) q *= std::pow(s[0] / s[j], alpha[j]);
      scale[layout_.index(m, k)] = q;
    }
  closed_ = BlockExponential(matrix.B, layout_.blocks(), scale, p0);
}

Polynomial quadratic_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::MatrixXd P = lyapunov_matrix(A, Q, "quadratic_lyapunov");
  const int n = static_cast<int>(P.rows());
  Polynomial V(n, 2);
  for (int k = 0; k < V.order().size(2); ++k) {
    const MultiIndex& alpha = V.order().monomial(2, k);
    int i = -1, j = -1;
    for (int s = 0; s < n; ++s)
      for (int e = 0; e < alpha[s]; ++e) (i < 0 ? i : j) = s;
    V.part(2)[k] = i == j ? P(i, i) : 2 * P(i, j);
  }
  return V;
}

}  // namespace lyapkit
