#include "symbolic/taylor_n.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <exception>

#include "lib/error.h"
#include "lib/poly/shared_order_internal.h"
#include "symbolic/dynamics_internal.h"
#include "symbolic/message_internal.h"
#include "symbolic/model/expression_system_internal.h"
#include "symbolic/model/real_constant_internal.h"
#include "symbolic/rational_internal.h"
#include "symbolic/taylor_n_internal.h"
#include "symbolic/taylor_system_internal.h"

namespace lyapkit {
namespace {

using internal::first_line;

constexpr double kEquilibriumResidual = 1e-9;  // |F_i(point)| accepted as 0 (Newton: 1e-12)

cln::cl_RA coefficient(const GiNaC::ex& c, double tolerance, const char* where, int component) {
  if (GiNaC::is_a<GiNaC::numeric>(c) && GiNaC::ex_to<GiNaC::numeric>(c).is_rational())
    return cln::the<cln::cl_RA>(GiNaC::ex_to<GiNaC::numeric>(c).to_cl_N());
  const auto v = internal::real_constant(c);
  if (!v || !std::isfinite(*v))
    throw Error(
        fmt::format("{}: component {} has a Taylor coefficient that is not a real "
                    "number: {}",
                    where, component + 1, fmt::streamed(c)));
  return internal::rationalize(*v, tolerance);
}

std::shared_ptr<TaylorSystemNData> zero_data(int n, int order) {
  auto data = std::make_shared<TaylorSystemNData>();
  data->order = internal::shared_monomial_order(n, order);
  data->parts.resize(n);
  for (auto& component : data->parts)
    for (int k = 0; k <= order; ++k) component.emplace_back(data->order->size(k), cln::cl_RA(0));
  return data;
}

}  // namespace

TaylorSystemN::TaylorSystemN(std::shared_ptr<const TaylorSystemNData> data)
    : data_(std::move(data)) {
  LYAPKIT_ASSERT(data_ && data_->order);
  const int n = data_->order->dimension(), order = data_->order->max_degree();
  LYAPKIT_ASSERT(static_cast<int>(data_->parts.size()) == n && order >= 1);
  for (int i = 0; i < n; ++i) {
    PolynomialN p(n, order);
    for (int k = 1; k <= order; ++k)
      for (int m = 0; m < data_->order->size(k); ++m)
        p.part(k)[m] = internal::to_double(data_->parts[i][k][m]);
    truncated_.push_back(std::move(p));
  }
}

int TaylorSystemN::dimension() const { return data_->order->dimension(); }
int TaylorSystemN::order() const { return data_->order->max_degree(); }

Eigen::MatrixXd TaylorSystemN::linear_part() const {
  const int n = dimension();
  Eigen::MatrixXd a(n, n);
  // Degree-1 monomials in graded order are x1, x2, …, xn.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = truncated_[i].part(1)[j];
  return a;
}

const PolynomialN& TaylorSystemN::truncated(int component) const {
  LYAPKIT_ASSERT(component >= 0 && component < dimension());
  return truncated_[component];
}

std::vector<RationalTermN> TaylorSystemN::exact_terms(int component) const {
  LYAPKIT_ASSERT(component >= 0 && component < dimension());
  std::vector<RationalTermN> out;
  for (int k = 1; k <= order(); ++k)
    for (int m = 0; m < data_->order->size(k); ++m) {
      const cln::cl_RA& c = data_->parts[component][k][m];
      if (!cln::zerop(c)) out.push_back({data_->order->monomial(k, m), internal::to_string(c)});
    }
  return out;
}

const std::string& TaylorSystemN::description() const { return data_->description; }

TaylorSystemN taylor_expand_n(const std::vector<GiNaC::ex>& f, const std::vector<GiNaC::symbol>& x,
                              const Eigen::VectorXd& point, const TaylorOptions& options,
                              std::string description, const char* where) {
  check_taylor_options(options, where);
  const int n = static_cast<int>(x.size());
  LYAPKIT_ASSERT(static_cast<int>(f.size()) == n);
  if (point.size() != n || !point.allFinite())
    throw Error(fmt::format("{}: the expansion point must be {} finite numbers", where, n));
  auto data = zero_data(n, options.order);
  const GiNaC::symbol t("t");
  GiNaC::lst shift;
  for (int j = 0; j < n; ++j)
    shift.append(x[j] == (point[j] == 0.0 ? GiNaC::ex(0) : GiNaC::ex(point[j])) + t * x[j]);
  for (int i = 0; i < n; ++i) {
    try {
      const GiNaC::ex poly =
          GiNaC::series_to_poly(f[i].subs(shift).series(t == 0, options.order + 1)).expand();
      if (poly.ldegree(t) < 0)
        throw Error(
            fmt::format("{}: component {} is singular at the expansion point", where, i + 1));
      const auto f0 = internal::real_constant(poly.coeff(t, 0));
      if (!f0 || !(std::abs(*f0) <= kEquilibriumResidual))
        throw Error(fmt::format("{}: the expansion point is not an equilibrium: F_{} = {}", where,
                                i + 1, fmt::streamed(poly.coeff(t, 0))));
      for (int k = 1; k <= options.order; ++k) {
        const GiNaC::ex part = poly.coeff(t, k);
        for (int m = 0; m < data->order->size(k); ++m) {
          const MultiIndex& alpha = data->order->monomial(k, m);
          GiNaC::ex c = part;
          for (int j = 0; j < n; ++j) c = c.coeff(x[j], alpha[j]);
          data->parts[i][k][m] = coefficient(c, options.rational_tolerance, where, i);
        }
      }
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw Error(fmt::format("{}: component {} has no Taylor series at the expansion point: {}",
                              where, i + 1, first_line(e.what())));
    }
  }
  data->description = std::move(description);
  return TaylorSystemN(std::move(data));
}

TaylorSystemN taylor_n(const TaylorSystem& system) {
  auto data = zero_data(2, system.order());
  for (int i = 0; i < 2; ++i)
    for (int k = 1; k <= system.order(); ++k)
      for (int a = 0; a <= k; ++a)  // x1^a x2^(k−a): index k − a in graded order
        data->parts[i][k][k - a] = system.data().parts[i][k][a];
  data->description = system.description();
  return TaylorSystemN(std::move(data));
}

TaylorSystemN taylor_gfl_n(const StageModel& stage, double sep_delta,
                           const TaylorOptions& options) {
  return taylor_n(taylor_gfl(stage, sep_delta, options));
}

TaylorSystemN taylor_n(const ExpressionSystem& system, const Eigen::VectorXd& point,
                       const TaylorOptions& options) {
  return taylor_expand_n(system.data().f, system.data().states, point, options,
                         fmt::format("{} about its equilibrium", system.name()), "taylor_n");
}

}  // namespace lyapkit
