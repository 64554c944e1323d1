#include "lib/poly/polynomial.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "lib/error.h"
#include "lib/poly/shared_order_internal.h"

namespace lyapkit {

Polynomial::Polynomial(int n, int degree) : order_(internal::shared_monomial_order(n, degree)) {
  for (int d = 0; d <= degree; ++d) parts_.emplace_back(order_->size(d), 0.0);
}

int Polynomial::checked_index(const MultiIndex& alpha) const {
  bool valid = order_ && static_cast<int>(alpha.size()) == dimension();
  for (int a : alpha) valid = valid && a >= 0;
  if (!valid || total_degree(alpha) > degree())
    throw Error(
        fmt::format("Polynomial: no term x^({}) in a polynomial of {} variables and "
                    "degree {}",
                    fmt::join(alpha, ","), dimension(), degree()));
  return order_->index(alpha);
}

double& Polynomial::at(const MultiIndex& alpha) {
  const int k = checked_index(alpha);
  return parts_[total_degree(alpha)][k];
}

double Polynomial::at(const MultiIndex& alpha) const {
  const int k = checked_index(alpha);
  return parts_[total_degree(alpha)][k];
}

std::pair<double, Eigen::VectorXd> Polynomial::value_and_gradient(const Eigen::VectorXd& x) const {
  return along(x).value_and_gradient(1.0);
}

RayPolynomial::RayPolynomial(const Polynomial& p, const Eigen::VectorXd& w) {
  const int n = p.dimension(), m = p.degree();
  if (w.size() != n)
    throw Error(fmt::format("Polynomial: a point of {} numbers for a polynomial of {} variables",
                            w.size(), n));
  v_.assign(std::max(m + 1, 1), 0.0);
  g_.assign(std::max(m, 1), Eigen::VectorXd::Zero(n));
  if (m < 0) return;
  Eigen::MatrixXd powers(n, m + 1);  // powers(i, e) = w_i^e
  for (int i = 0; i < n; ++i) {
    powers(i, 0) = 1.0;
    for (int e = 1; e <= m; ++e) powers(i, e) = powers(i, e - 1) * w[i];
  }
  for (int d = 0; d <= m; ++d) {
    const auto& monomials = p.order().monomials(d);
    for (size_t k = 0; k < monomials.size(); ++k) {
      const double c = p.part(d)[k];
      if (c == 0.0) continue;
      const MultiIndex& alpha = monomials[k];
      double term = c;
      for (int i = 0; i < n; ++i) term *= powers(i, alpha[i]);
      v_[d] += term;
      for (int j = 0; j < n; ++j) {
        if (alpha[j] == 0) continue;
        double dj = c * alpha[j];
        for (int i = 0; i < n; ++i) dj *= powers(i, i == j ? alpha[i] - 1 : alpha[i]);
        g_[d - 1][j] += dj;
      }
    }
  }
}

double RayPolynomial::value(double r) const {
  double v = 0.0;
  for (size_t m = v_.size(); m-- > 0;) v = v * r + v_[m];
  return v;
}

std::pair<double, Eigen::VectorXd> RayPolynomial::value_and_gradient(double r) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(g_.front().size());
  for (size_t m = g_.size(); m-- > 0;) g = g * r + g_[m];
  return {value(r), g};
}

double Polynomial::value(const Eigen::VectorXd& x) const { return value_and_gradient(x).first; }

Eigen::VectorXd Polynomial::gradient(const Eigen::VectorXd& x) const {
  return value_and_gradient(x).second;
}

Eigen::MatrixXd quadratic_form(int n, const std::vector<double>& q) {
  const MonomialOrder order(n, 2);
  if (static_cast<int>(q.size()) != order.size(2))
    throw Error(
        fmt::format("quadratic_form: {} coefficients for the {} monomials x_i x_j of {} "
                    "variables",
                    q.size(), order.size(2), n));
  Eigen::MatrixXd out(n, n);
  for (int k = 0; k < order.size(2); ++k) {
    std::vector<int> at;  // the variables of monomial k, with multiplicity
    for (int j = 0; j < n; ++j)
      for (int e = 0; e < order.monomial(2, k)[j]; ++e) at.push_back(j);
    if (at[0] == at[1]) {
      out(at[0], at[0]) = q[k];
    } else {
      out(at[0], at[1]) = out(at[1], at[0]) = q[k] / 2;
    }
  }
  return out;
}

std::vector<Polynomial::Term> Polynomial::terms() const {
  std::vector<Term> out;
  for (int d = 0; d <= degree(); ++d)
    for (size_t k = 0; k < parts_[d].size(); ++k)
      if (parts_[d][k] != 0.0) out.push_back({order_->monomial(d, k), parts_[d][k]});
  return out;
}

}  // namespace lyapkit
