#include "symbolic/zubov.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "lib/error.h"
#include "lib/system.h"
#include "symbolic/osborne_internal.h"
#include "symbolic/rational_internal.h"
#include "symbolic/scalar_internal.h"
#include "symbolic/taylor_system_internal.h"
#include "symbolic/zubov_tridiagonal_internal.h"

namespace lyapkit {
namespace {

using Rational = cln::cl_RA;
template <class S>
using Form = std::vector<S>;  // a homogeneous part, coefficients in graded order

constexpr double kIllConditionedRcond = 1e-12;

// The recursion's inputs in one arithmetic: F_k (k = 1..M − 1), φ_k (k = 0..M), A.
template <class S>
struct Problem {
  const MonomialOrder* order;
  std::vector<std::vector<Form<S>>> f;  // f[i][k]
  std::vector<Form<S>> phi;
  std::vector<std::vector<S>> a;  // a[i][j] = ∂F_i/∂x_j at 0
};

template <class S>
Problem<S> make_problem(const TaylorSystem& system, const MonomialOrder& order,
                        const ZubovOptions& options) {
  const int n = system.dimension(), degree = options.degree;
  Problem<S> p{&order, {}, {}, {}};
  p.f.resize(n);
  for (int i = 0; i < n; ++i) {
    p.f[i].resize(degree);
    for (int k = 1; k < degree; ++k)
      for (int m = 0; m < order.size(k); ++m)
        p.f[i][k].push_back(taylor_coefficient<S>(system, i, k, m));
    p.a.push_back(p.f[i][1]);  // degree-1 monomials are x1..xn
  }
  for (int k = 0; k <= degree; ++k) p.phi.emplace_back(order.size(k), S(0));
  for (int m = 0; m < order.size(2); ++m) p.phi[2][m] = internal::from_double<S>(options.q[m]);
  for (const auto& t : options.phi_higher) {
    S& c = p.phi[total_degree(t.alpha)][order.index(t.alpha)];
    c = c + internal::from_double<S>(t.value);
  }
  return p;
}

// out += sign · a · b.
template <class S>
void accumulate(const MonomialOrder& order, Form<S>& out, const Form<S>& a, int da,
                const Form<S>& b, int db, int sign) {
  const int n = order.dimension();
  int sum[kMaxStates];
  for (size_t kb = 0; kb < b.size(); ++kb) {
    if (internal::is_zero(b[kb])) continue;
    const MultiIndex& beta = order.monomial(db, kb);
    for (size_t ka = 0; ka < a.size(); ++ka) {
      if (internal::is_zero(a[ka])) continue;
      const MultiIndex& alpha = order.monomial(da, ka);
      for (int j = 0; j < n; ++j) sum[j] = alpha[j] + beta[j];
      S& c = out[order.index(sum)];
      c = sign > 0 ? c + a[ka] * b[kb] : c - a[ka] * b[kb];
    }
  }
}

// out += sign · ∇v·g, v of degree dv, each g[j] of degree dg.
template <class S>
void accumulate_gradient(const MonomialOrder& order, Form<S>& out, const Form<S>& v, int dv,
                         const std::vector<const Form<S>*>& g, int dg, int sign) {
  const int n = order.dimension();
  for (int j = 0; j < n; ++j) {
    Form<S> dj(order.size(dv - 1), S(0));  // ∂v/∂x_j
    int lowered[kMaxStates];
    for (int k = 0; k < order.size(dv); ++k) {
      const MultiIndex& alpha = order.monomial(dv, k);
      if (alpha[j] == 0 || internal::is_zero(v[k])) continue;
      std::copy(alpha.begin(), alpha.end(), lowered);
      --lowered[j];
      dj[order.index(lowered)] = S(alpha[j]) * v[k];
    }
    accumulate(order, out, dj, dv - 1, *g[j], dg, sign);
  }
}

// One nonzero contribution to L_m; entries at the same place add up.
template <class S>
struct Entry {
  int row, col;
  S value;
};

// L_m V = ∇V·(Ax) on degree-m forms: column α gets α_j A_jk at the row of α − e_j + e_k.
template <class S>
std::vector<Entry<S>> lie_operator(const Problem<S>& p, int m) {
  const MonomialOrder& order = *p.order;
  const int n = order.dimension();
  std::vector<Entry<S>> entries;
  int shifted[kMaxStates];
  for (int col = 0; col < order.size(m); ++col) {
    const MultiIndex& alpha = order.monomial(m, col);
    for (int j = 0; j < n; ++j) {
      if (alpha[j] == 0) continue;
      for (int k = 0; k < n; ++k) {
        if (internal::is_zero(p.a[j][k])) continue;
        std::copy(alpha.begin(), alpha.end(), shifted);
        --shifted[j];
        ++shifted[k];
        entries.push_back({order.index(shifted), col, S(alpha[j]) * p.a[j][k]});
      }
    }
  }
  return entries;
}

// Sparse exact Gaussian elimination: per column, the pivot is the remaining row with the
// fewest entries (limits fill-in). Throws Error if L_m is singular.
Form<Rational> solve_exact(const std::vector<Entry<Rational>>& entries, Form<Rational> b, int m) {
  const int size = static_cast<int>(b.size());
  std::vector<std::map<int, Rational>> rows(size);
  for (const auto& e : entries) rows[e.row][e.col] = rows[e.row][e.col] + e.value;
  for (auto& row : rows)
    for (auto it = row.begin(); it != row.end();)
      it = cln::zerop(it->second) ? row.erase(it) : ++it;
  std::vector<int> pivot_row(size, -1);
  std::vector<bool> used(size, false);
  for (int c = 0; c < size; ++c) {
    int best = -1;
    for (int r = 0; r < size; ++r)
      if (!used[r] && rows[r].count(c) && (best < 0 || rows[r].size() < rows[best].size()))
        best = r;
    if (best < 0)
      throw Error(fmt::format("zubov: L_{} is singular (eigenvalues of A in resonance)", m));
    used[best] = true;
    pivot_row[c] = best;
    const Rational pivot = rows[best].at(c);
    for (int r = 0; r < size; ++r) {
      if (used[r]) continue;
      const auto hit = rows[r].find(c);
      if (hit == rows[r].end()) continue;
      const Rational factor = hit->second / pivot;
      for (const auto& [col, value] : rows[best]) {
        Rational& target = rows[r][col];
        target = target - factor * value;
        if (cln::zerop(target)) rows[r].erase(col);
      }
      b[r] = b[r] - factor * b[best];
    }
  }
  Form<Rational> x(size, 0);
  for (int c = size - 1; c >= 0; --c) {
    const auto& row = rows[pivot_row[c]];  // columns ≥ c only
    Rational s = b[pivot_row[c]];
    for (const auto& [col, value] : row)
      if (col > c) s = s - value * x[col];
    x[c] = s / row.at(c);
  }
  return x;
}

// LU of the balanced D⁻¹ L_m D, D = diag(Π s_j^α_j); records the smallest reciprocal
// condition number.
Form<double> solve_double(const std::vector<Entry<double>>& entries, const Form<double>& b,
                          const MonomialOrder& order, int m, const std::vector<double>& scales,
                          double& min_rcond) {
  const int size = static_cast<int>(b.size());
  Eigen::VectorXd d(size);
  for (int k = 0; k < size; ++k) {
    d[k] = 1.0;
    const MultiIndex& alpha = order.monomial(m, k);
    for (int j = 0; j < order.dimension(); ++j) d[k] *= std::pow(scales[j], alpha[j]);
  }
  // Factored in the reverse of the graded order (x_n^m first): for n = 2 symbolic/zubov.cpp's
  // layout, whose pivot sequence loses fewer digits on eq. (3) than the forward one.
  const auto rev = [size](int k) { return size - 1 - k; };
  Eigen::MatrixXd balanced = Eigen::MatrixXd::Zero(size, size);
  Eigen::VectorXd rhs(size);
  for (const auto& e : entries) balanced(rev(e.row), rev(e.col)) += e.value * d[e.col] / d[e.row];
  for (int k = 0; k < size; ++k) rhs[rev(k)] = b[k] / d[k];
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(balanced);
  min_rcond = std::min(min_rcond, lu.rcond());
  const Eigen::VectorXd y = lu.solve(rhs);
  Form<double> x(size);
  for (int k = 0; k < size; ++k) x[k] = d[k] * y[rev(k)];
  return x;
}

// V_2..V_M of eq. (11)-(12) (form kW: without the φ·V sum).
template <class S, class Solve>
std::vector<Form<S>> recursion(const Problem<S>& p, int degree, ZubovForm form, Solve&& solve) {
  const MonomialOrder& order = *p.order;
  const int n = order.dimension();
  std::vector<Form<S>> v(degree + 1);
  for (int m = 2; m <= degree; ++m) {
    Form<S> r(order.size(m));
    for (size_t k = 0; k < r.size(); ++k) r[k] = -p.phi[m][k];
    if (form == ZubovForm::kV)
      for (int k = 2; k <= m - 2; ++k) accumulate(order, r, p.phi[m - k], m - k, v[k], k, +1);
    for (int k = 2; k <= m - 1; ++k) {
      std::vector<const Form<S>*> g;
      for (int i = 0; i < n; ++i) g.push_back(&p.f[i][m + 1 - k]);
      accumulate_gradient(order, r, v[k], k, g, m + 1 - k, -1);
    }
    v[m] = solve(lie_operator(p, m), std::move(r), m);
  }
  return v;
}

template <class S>
Polynomial to_polynomial(const std::vector<Form<S>>& v, int n, int degree) {
  Polynomial out(n, degree);
  for (int m = 2; m <= degree; ++m)
    for (size_t k = 0; k < v[m].size(); ++k) out.part(m)[k] = internal::to_double(v[m][k]);
  return out;
}

// The quadratic part of φ that options select for n states.
std::vector<double> quadratic_phi(const ZubovOptions& options, int n) {
  return options.q.empty() ? default_phi(n) : options.q;
}

void validate(const TaylorSystem& system, const ZubovOptions& options) {
  const int n = system.dimension(), degree = options.degree;
  if (degree < kMinZubovDegree || degree > kMaxZubovDegree)
    throw Error(fmt::format("zubov: degree must be {}..{}, got {}", kMinZubovDegree,
                            kMaxZubovDegree, degree));
  const size_t quadratic = static_cast<size_t>(n * (n + 1) / 2);
  if (!options.q.empty() && options.q.size() != quadratic)
    throw Error(
        fmt::format("zubov: q must hold the {} coefficients of x_i x_j (i <= j) for {} "
                    "states, got {}",
                    quadratic, n, options.q.size()));
  if (!phi_positive_definite(quadratic_phi(options, n), n))
    throw Error(
        fmt::format("zubov: phi must be positive definite, got q = {}", fmt::join(options.q, ",")));
  for (const auto& t : options.phi_higher) {
    bool valid = static_cast<int>(t.alpha.size()) == n && std::isfinite(t.value);
    for (int e : t.alpha) valid = valid && e >= 0;
    if (!valid || total_degree(t.alpha) < 3 || total_degree(t.alpha) > degree)
      throw Error(
          fmt::format("zubov: phi term {}*x^({}) must be finite with {} exponents of "
                      "total degree 3..{} (the degree M)",
                      t.value, fmt::join(t.alpha, ","), n, degree));
  }
  if (system.order() < degree - 1)
    throw Error(fmt::format("zubov: degree {} needs Taylor order >= {}, the system has {}", degree,
                            degree - 1, system.order()));
  if (!is_hurwitz(system.linear_part()))
    throw Error(
        fmt::format("zubov: linearisation is not Hurwitz (eigenvalues {} of A); the origin "
                    "must be asymptotically stable",
                    eigenvalues_text(system.linear_part())));
}

// Throws Error naming the first coefficient of V^(M) that is not finite.
void require_finite(const ZubovResult& result, const ZubovOptions& options) {
  bool finite = true;
  for (int m = 0; m <= result.V.degree(); ++m)
    for (double c : result.V.part(m)) finite = finite && std::isfinite(c);
  if (finite) return;
  for (const auto& t : result.V.terms()) {
    if (std::isfinite(t.value)) continue;
    std::vector<std::string> powers;  // x1^i*x2^j*...
    for (size_t j = 0; j < t.alpha.size(); ++j)
      powers.push_back(fmt::format("x{}^{}", j + 1, t.alpha[j]));
    throw Error(fmt::format(
        "zubov: the coefficient of {} in {}^({}) is not finite ({}): it overflows double; phi "
        "(q = {} and its higher terms) is far too large",
        fmt::join(powers, "*"), form_name(options.form), options.degree, t.value,
        fmt::join(options.q, ",")));
  }
}

}  // namespace

std::vector<double> default_phi(int n) {
  std::vector<double> q;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) q.push_back(i != j ? 0.0 : i == 0 ? 1.0 : 0.05);
  return q;
}

bool phi_positive_definite(const std::vector<double>& q, int n) {
  if (q.size() != static_cast<size_t>(n * (n + 1) / 2)) return false;
  const Eigen::MatrixXd form = quadratic_form(n, q);
  return form.allFinite() && form.diagonal().minCoeff() > 0.0 &&
         Eigen::LLT<Eigen::MatrixXd>(form).info() == Eigen::Success;
}

ZubovResult zubov(const TaylorSystem& system, const ZubovOptions& given) {
  validate(system, given);
  const int n = system.dimension(), degree = given.degree;
  ZubovOptions options = given;
  options.q = quadratic_phi(given, n);
  if (n == 2) {
    ZubovResult two = internal::zubov_tridiagonal(system, options);
    require_finite(two, options);
    return two;
  }
  const MonomialOrder order(n, degree);
  ZubovResult result;
  if (options.arithmetic == Arithmetic::kExact) {
    const auto p = make_problem<Rational>(system, order, options);
    const auto v = recursion(p, degree, options.form, [](const auto& l, Form<Rational> r, int m) {
      return solve_exact(l, std::move(r), m);
    });
    result.V = to_polynomial(v, n, degree);
    for (int m = 2; m <= degree; ++m)
      for (int k = 0; k < order.size(m); ++k)
        if (!cln::zerop(v[m][k]))
          result.exact_terms.push_back({order.monomial(m, k), internal::to_string(v[m][k])});
    result.message = fmt::format("{}-form degree {}, {} states, exact rational recursion",
                                 form_name(options.form), degree, n);
  } else {
    const auto p = make_problem<double>(system, order, options);
    const std::vector<double> scales =
        internal::osborne_scales(n, [&](int i, int j) { return p.a[i][j]; });
    double min_rcond = 1.0;
    const auto v = recursion(p, degree, options.form, [&](const auto& l, Form<double> r, int m) {
      return solve_double(l, r, order, m, scales, min_rcond);
    });
    result.V = to_polynomial(v, n, degree);
    if (min_rcond < kIllConditionedRcond) result.status = ZubovStatus::kIllConditioned;
    result.message =
        fmt::format("{}-form degree {}, {} states, double recursion, min rcond(L_m) = {:.3g}{}",
                    form_name(options.form), degree, n, min_rcond,
                    result.status == ZubovStatus::kOk ? "" : " (ill-conditioned)");
  }
  require_finite(result, options);
  return result;
}

}  // namespace lyapkit
