#include "symbolic/zubov_tridiagonal_internal.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "lib/error.h"
#include "symbolic/rational_internal.h"
#include "symbolic/scalar_internal.h"
#include "symbolic/scaled_form_internal.h"
#include "symbolic/taylor_system_internal.h"

namespace lyapkit {
namespace {

using Rational = cln::cl_RA;
using internal::HomogeneousForm;
using internal::ScaledForm;
// A homogeneous form in arithmetic S: exact forms are integers over a common denominator.
template <class S>
struct FormOf {
  using type = HomogeneousForm<S>;
};
template <>
struct FormOf<Rational> {
  using type = ScaledForm;
};
template <class S>
using Form = typename FormOf<S>::type;
template <class S>
using Matrix2 = std::array<std::array<S, 2>, 2>;

constexpr double kIllConditionedRcond = 1e-12;

int degree_of(const Form<double>& f) { return static_cast<int>(f.size()) - 1; }

// out += sign · a · b (truncated coefficient arrays; zero coefficients skipped). The exact
// overload is internal::accumulate.
void accumulate(Form<double>& out, const Form<double>& a, const Form<double>& b, int sign) {
  LYAPKIT_ASSERT(degree_of(out) == degree_of(a) + degree_of(b));
  for (size_t j = 0; j < b.size(); ++j) {
    if (internal::is_zero(b[j])) continue;
    for (size_t i = 0; i < a.size(); ++i) {
      if (internal::is_zero(a[i])) continue;
      if (sign > 0) {
        out[i + j] = out[i + j] + a[i] * b[j];
      } else {
        out[i + j] = out[i + j] - a[i] * b[j];
      }
    }
  }
}

// ∂v/∂x1 and ∂v/∂x2, degree k − 1. The exact overload is internal::gradient.
std::array<Form<double>, 2> gradient(const Form<double>& v) {
  const int k = degree_of(v);
  std::array<Form<double>, 2> d{Form<double>(k), Form<double>(k)};
  for (int i = 0; i < k; ++i) {
    d[0][i] = (i + 1) * v[i + 1];
    d[1][i] = (k - i) * v[i];
  }
  return d;
}

// out += sign · ∇v·(g1, g2); exact forms find internal::gradient and accumulate by ADL.
template <class F>
void accumulate_gradient(F& out, const F& v, const F& g1, const F& g2, int sign) {
  const auto d = gradient(v);
  accumulate(out, d[0], g1, sign);
  accumulate(out, d[1], g2, sign);
}

// L_m in the basis x1^i x2^(m−i), i = 0..m: row i reads sub[i − 1]·v[i − 1] + diag[i]·v[i]
// + super[i]·v[i + 1].
template <class S>
struct Tridiagonal {
  std::vector<S> sub, diag, super;
};

template <class S>
Tridiagonal<S> lie_operator(const Matrix2<S>& a, int m) {
  Tridiagonal<S> l;
  for (int i = 0; i <= m; ++i) {
    l.diag.push_back(S(i) * a[0][0] + S(m - i) * a[1][1]);
    if (i < m) l.super.push_back(S(i + 1) * a[0][1]);
    if (i > 0) l.sub.push_back(S(m - i + 1) * a[1][0]);
  }
  return l;
}

// det L_m (the continuant recurrence; no division, so zero leading minors are fine).
cln::cl_I determinant(const Tridiagonal<cln::cl_I>& l) {
  cln::cl_I before = 1, det = l.diag[0];
  for (size_t k = 1; k < l.diag.size(); ++k) {
    const cln::cl_I next = l.diag[k] * det - l.sub[k - 1] * l.super[k - 1] * before;
    before = det;
    det = next;
  }
  return det;
}

// Fraction-free Gaussian elimination: row k + 1 becomes pivot·(row k + 1) − sub·(row k), in
// integers, with a row swap (upper bandwidth 2) only where a pivot is zero. Each row is scaled
// once, so the numbers grow linearly. Back substitution runs on det·x, an integer vector
// (Cramer), so every division in it is exact.
ScaledForm solve(const Tridiagonal<Rational>& rational_l, const ScaledForm& b) {
  // λ L_m in integers, λ the common denominator of its entries.
  cln::cl_I lambda = 1;
  for (const auto* entries : {&rational_l.sub, &rational_l.diag, &rational_l.super})
    for (const auto& e : *entries) lambda = cln::lcm(lambda, cln::denominator(e));
  const auto integers = [&](const std::vector<Rational>& entries) {
    std::vector<cln::cl_I> out;
    for (const auto& e : entries) out.push_back(cln::the<cln::cl_I>(e * lambda));
    return out;
  };
  const Tridiagonal<cln::cl_I> l{integers(rational_l.sub), integers(rational_l.diag),
                                 integers(rational_l.super)};
  const cln::cl_I det = determinant(l);
  LYAPKIT_ASSERT(!cln::zerop(det));  // L_m is nonsingular when A is Hurwitz
  const int n = static_cast<int>(b.num.size());
  std::vector<cln::cl_I> d = l.diag, du = l.super, du2(n, 0), c = b.num;
  du.push_back(0);
  for (int k = 0; k + 1 < n; ++k) {
    if (cln::zerop(d[k])) {
      LYAPKIT_ASSERT(!cln::zerop(l.sub[k]));
      // Swap rows k and k + 1; the old row k has nothing left to eliminate in column k.
      const cln::cl_I old_du = du[k];
      d[k] = l.sub[k];
      du[k] = d[k + 1];
      du2[k] = du[k + 1];
      d[k + 1] = old_du;
      du[k + 1] = 0;
      std::swap(c[k], c[k + 1]);
    } else {
      d[k + 1] = d[k] * d[k + 1] - l.sub[k] * du[k];
      du[k + 1] = d[k] * du[k + 1];
      c[k + 1] = d[k] * c[k + 1] - l.sub[k] * c[k];
    }
  }
  // L_m x = b.num / b.den ⇔ (λ L_m) x = λ b.num / b.den: x = λ X / (det · b.den) with
  // X = det·x̃, (λ L_m) x̃ = b.num.
  ScaledForm x{std::vector<cln::cl_I>(n), cln::abs(det) * b.den};
  for (int k = n - 1; k >= 0; --k) {
    LYAPKIT_ASSERT(!cln::zerop(d[k]));
    cln::cl_I s = det * c[k];
    if (k + 1 < n) s = s - du[k] * x.num[k + 1];
    if (k + 2 < n) s = s - du2[k] * x.num[k + 2];
    x.num[k] = cln::exquo(s, d[k]);
  }
  const cln::cl_I factor = cln::minusp(det) ? -lambda : lambda;
  for (auto& c_k : x.num) c_k = factor * c_k;
  internal::reduce(x);
  return x;
}

// Scale s of the similarity diag(s^i) that balances L_m's off-diagonals (|a12| s = |a21| / s):
// the monomial basis is badly scaled when x1 and x2 are (|a21| ≫ |a12| for eq. (3)).
double balance_scale(const Matrix2<double>& a) {
  return a[0][1] != 0.0 && a[1][0] != 0.0 ? std::sqrt(std::abs(a[1][0] / a[0][1])) : 1.0;
}

// Partial-pivoting LU of the balanced L_m; records the smallest reciprocal condition number.
Form<double> solve(const Tridiagonal<double>& l, const Form<double>& b, double scale,
                   double& min_rcond) {
  const int n = static_cast<int>(b.size());
  Eigen::VectorXd d(n);  // diag(s^i)
  for (int i = 0; i < n; ++i) d[i] = std::pow(scale, i);
  Eigen::MatrixXd balanced = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    balanced(i, i) = l.diag[i];
    if (i + 1 < n) balanced(i, i + 1) = l.super[i] * scale;
    if (i > 0) balanced(i, i - 1) = l.sub[i - 1] / scale;
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(balanced);
  min_rcond = std::min(min_rcond, lu.rcond());
  const Eigen::VectorXd x =
      d.cwiseProduct(lu.solve(Eigen::Map<const Eigen::VectorXd>(b.data(), n).cwiseQuotient(d)));
  return Form<double>(x.data(), x.data() + n);
}

// The recursion's inputs in one arithmetic: F_k (k = 1..M − 1) and φ_k (k = 0..M).
template <class S>
struct Problem {
  std::array<std::vector<Form<S>>, 2> f;
  std::vector<Form<S>> phi;
  Matrix2<S> a;  // A: (Ax)_n = a[n][0] x1 + a[n][1] x2
};

// f in the form type of its arithmetic.
const Form<double>& as_form(const Form<double>& f) { return f; }
ScaledForm as_form(const HomogeneousForm<Rational>& f) { return internal::scaled(f); }

template <class S>
Problem<S> make_problem(const TaylorSystem& system, const ZubovOptions& options) {
  const int degree = options.degree;
  Problem<S> p;
  for (int n = 0; n < 2; ++n) {
    p.f[n].resize(degree);
    for (int k = 1; k < degree; ++k) {
      HomogeneousForm<S> part;
      // x1^i x2^(k−i) has graded index k − i.
      for (int i = 0; i <= k; ++i) part.push_back(taylor_coefficient<S>(system, n, k, k - i));
      p.f[n][k] = as_form(part);
    }
    p.a[n] = {taylor_coefficient<S>(system, n, 1, 0), taylor_coefficient<S>(system, n, 1, 1)};
  }
  std::vector<HomogeneousForm<S>> phi;
  for (int k = 0; k <= degree; ++k) phi.emplace_back(k + 1, S(0));
  phi[2] = {internal::from_double<S>(options.q[2]), internal::from_double<S>(options.q[1]),
            internal::from_double<S>(options.q[0])};
  for (const auto& t : options.phi_higher)
    phi[t.alpha[0] + t.alpha[1]][t.alpha[0]] =
        phi[t.alpha[0] + t.alpha[1]][t.alpha[0]] + internal::from_double<S>(t.value);
  for (const auto& part : phi) p.phi.push_back(as_form(part));
  return p;
}

// −φ_m, the start of R_m.
Form<double> minus_phi(const Problem<double>& p, const std::vector<Form<double>>&, int m) {
  Form<double> r(m + 1);
  for (int i = 0; i <= m; ++i) r[i] = -p.phi[m][i];
  return r;
}

// Exact: over a denominator that every product of R_m's sums divides, the lcm of V_2..V_{m−1}'s
// denominators times that of φ_2..φ_m's and F_1..F_{m−1}'s.
ScaledForm minus_phi(const Problem<Rational>& p, const std::vector<ScaledForm>& v, int m) {
  cln::cl_I values = 1, data = 1;
  for (int k = 2; k < m; ++k) values = cln::lcm(values, v[k].den);
  for (int k = 2; k <= m; ++k) data = cln::lcm(data, p.phi[k].den);
  for (const auto& f : p.f)
    for (int k = 1; k < m; ++k) data = cln::lcm(data, f[k].den);
  ScaledForm r{{}, values * data};
  const cln::cl_I factor = cln::exquopos(r.den, p.phi[m].den);
  for (const auto& c : p.phi[m].num) r.num.push_back(-factor * c);
  return r;
}

// V_2..V_M of eq. (11)-(12) (form kW: without the φ·V sum).
template <class S, class Solve>
std::vector<Form<S>> recursion(const Problem<S>& p, int degree, ZubovForm form, Solve&& solve_l) {
  std::vector<Form<S>> v(degree + 1);
  for (int m = 2; m <= degree; ++m) {
    Form<S> r = minus_phi(p, v, m);
    if (form == ZubovForm::kV)
      for (int k = 2; k <= m - 2; ++k) accumulate(r, p.phi[m - k], v[k], +1);
    for (int k = 2; k <= m - 1; ++k)
      accumulate_gradient(r, v[k], p.f[0][m + 1 - k], p.f[1][m + 1 - k], -1);
    v[m] = solve_l(lie_operator(p.a, m), std::move(r));
  }
  return v;
}

template <class S>
Polynomial to_polynomial(const std::vector<HomogeneousForm<S>>& v, int degree) {
  Polynomial out(2, degree);
  for (int m = 2; m <= degree; ++m)
    for (int i = 0; i <= m; ++i) out.part(m)[m - i] = internal::to_double(v[m][i]);
  return out;
}

}  // namespace

namespace internal {

ZubovResult zubov_tridiagonal(const TaylorSystem& system, const ZubovOptions& options) {
  const int degree = options.degree;
  ZubovResult result;
  if (options.arithmetic == Arithmetic::kExact) {
    const Problem<Rational> p = make_problem<Rational>(system, options);
    const auto scaled_v =
        recursion(p, degree, options.form,
                  [](const Tridiagonal<Rational>& l, const ScaledForm& r) { return solve(l, r); });
    std::vector<HomogeneousForm<Rational>> v(degree + 1);
    for (int m = 2; m <= degree; ++m) v[m] = internal::rationals(scaled_v[m]);
    result.V = to_polynomial(v, degree);
    for (int m = 2; m <= degree; ++m)
      for (int i = m; i >= 0; --i)
        if (!cln::zerop(v[m][i]))
          result.exact_terms.push_back({{i, m - i}, internal::to_string(v[m][i])});
    result.message =
        fmt::format("{}-form degree {}, exact rational recursion", form_name(options.form), degree);
  } else {
    const Problem<double> p = make_problem<double>(system, options);
    const double scale = balance_scale(p.a);
    double min_rcond = 1.0;
    const auto v = recursion(p, degree, options.form,
                             [&](const Tridiagonal<double>& l, const Form<double>& r) {
                               return solve(l, r, scale, min_rcond);
                             });
    result.V = to_polynomial(v, degree);
    if (min_rcond < kIllConditionedRcond) result.status = ZubovStatus::kIllConditioned;
    result.message = fmt::format("{}-form degree {}, double recursion, min rcond(L_m) = {:.3g}{}",
                                 form_name(options.form), degree, min_rcond,
                                 result.status == ZubovStatus::kOk ? "" : " (ill-conditioned)");
  }
  return result;
}

}  // namespace internal
}  // namespace lyapkit
