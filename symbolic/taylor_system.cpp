#include "symbolic/taylor_system.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <exception>

#include "lib/error.h"
#include "lib/poly/shared_order_internal.h"
#include "symbolic/message_internal.h"
#include "symbolic/model/expression_system_internal.h"
#include "symbolic/model/real_constant_internal.h"
#include "symbolic/rational_internal.h"
#include "symbolic/taylor_system_internal.h"

namespace lyapkit {
namespace {

using internal::first_line;

constexpr double kMaxRationalTolerance = 1e-6;
constexpr double kEquilibriumResidual = 1e-9;  // |F_i(point)| accepted as 0 (Newton: 1e-12)

// An exact rational for a coefficient expression: exact numbers as they are, anything else
// (floats, sin(1/2), Pi) evaluated and rationalised.
cln::cl_RA coefficient(const GiNaC::ex& c, double tolerance, const char* where, int component) {
  if (GiNaC::is_a<GiNaC::numeric>(c) && GiNaC::ex_to<GiNaC::numeric>(c).is_rational())
    return cln::the<cln::cl_RA>(GiNaC::ex_to<GiNaC::numeric>(c).to_cl_N());
  const auto v = internal::real_constant(c);
  if (!v || !std::isfinite(*v))
    throw Error(fmt::format("{}: f{} has a Taylor coefficient that is not a real number: {}", where,
                            component + 1, fmt::streamed(c)));
  return internal::rationalize(*v, tolerance);
}

}  // namespace

TaylorSystemData::TaylorSystemData(int n, int degree)
    : order(internal::shared_monomial_order(n, degree)), parts(n) {
  for (auto& component : parts)
    for (int k = 0; k <= degree; ++k) component.emplace_back(order->size(k), cln::cl_RA(0));
}

TaylorSystem::TaylorSystem(std::shared_ptr<const TaylorSystemData> data) : data_(std::move(data)) {
  LYAPKIT_ASSERT(data_ && data_->order);
  const int n = data_->order->dimension(), order = data_->order->max_degree();
  LYAPKIT_ASSERT(static_cast<int>(data_->parts.size()) == n && order >= 1);
  for (int i = 0; i < n; ++i) {
    Polynomial p(n, order);
    for (int k = 1; k <= order; ++k)
      for (int m = 0; m < data_->order->size(k); ++m)
        p.part(k)[m] = internal::to_double(data_->parts[i][k][m]);
    truncated_.push_back(std::move(p));
  }
}

int TaylorSystem::dimension() const { return data_->order->dimension(); }
int TaylorSystem::order() const { return data_->order->max_degree(); }

Eigen::MatrixXd TaylorSystem::linear_part() const {
  const int n = dimension();
  Eigen::MatrixXd a(n, n);
  // Degree-1 monomials in graded order are x1, x2, …, xn.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = truncated_[i].part(1)[j];
  return a;
}

const Polynomial& TaylorSystem::truncated(int component) const {
  LYAPKIT_ASSERT(component >= 0 && component < dimension());
  return truncated_[component];
}

std::vector<RationalTerm> TaylorSystem::exact_terms(int component) const {
  LYAPKIT_ASSERT(component >= 0 && component < dimension());
  std::vector<RationalTerm> out;
  for (int k = 1; k <= order(); ++k)
    for (int m = 0; m < data_->order->size(k); ++m) {
      const cln::cl_RA& c = data_->parts[component][k][m];
      if (!cln::zerop(c)) out.push_back({data_->order->monomial(k, m), internal::to_string(c)});
    }
  return out;
}

const std::string& TaylorSystem::description() const { return data_->description; }

void check_taylor_options(const TaylorOptions& options, const char* where) {
  if (options.order < 1 || options.order > kMaxTaylorOrder)
    throw Error(fmt::format("{}: Taylor order must be 1..{}, got {}", where, kMaxTaylorOrder,
                            options.order));
  if (!(options.rational_tolerance >= 0.0 && options.rational_tolerance <= kMaxRationalTolerance))
    throw Error(fmt::format("{}: rational_tolerance must be in [0, {}], got {}", where,
                            kMaxRationalTolerance, options.rational_tolerance));
}

TaylorSystem taylor_expand(const std::vector<GiNaC::ex>& f, const std::vector<GiNaC::symbol>& x,
                           const Eigen::VectorXd& point, const TaylorOptions& options,
                           std::string description, const char* where, const char* point_name) {
  check_taylor_options(options, where);
  const int n = static_cast<int>(x.size());
  LYAPKIT_ASSERT(static_cast<int>(f.size()) == n);
  if (point.size() != n || !point.allFinite())
    throw Error(fmt::format("{}: the expansion point must be {} finite numbers", where, n));
  auto data = std::make_shared<TaylorSystemData>(n, options.order);
  const GiNaC::symbol t("t");
  GiNaC::lst shift;
  for (int j = 0; j < n; ++j)
    shift.append(x[j] == (point[j] == 0.0 ? GiNaC::ex(0) : GiNaC::ex(point[j])) + t * x[j]);
  for (int i = 0; i < n; ++i) {
    try {
      const GiNaC::ex poly =
          GiNaC::series_to_poly(f[i].subs(shift).series(t == 0, options.order + 1)).expand();
      if (poly.ldegree(t) < 0)
        throw Error(fmt::format("{}: f{} is singular at {}", where, i + 1, point_name));
      const auto f0 = internal::real_constant(poly.coeff(t, 0));
      if (!f0 || !(std::abs(*f0) <= kEquilibriumResidual))
        throw Error(fmt::format("{}: {} is not an equilibrium: f{} = {}", where, point_name, i + 1,
                                fmt::streamed(poly.coeff(t, 0))));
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
      throw Error(fmt::format("{}: f{} has no Taylor series at {}: {}", where, i + 1, point_name,
                              first_line(e.what())));
    }
  }
  data->description = std::move(description);
  return TaylorSystem(std::move(data));
}

TaylorSystem taylor_about(const ExpressionSystem& system, const Eigen::VectorXd& point,
                          const TaylorOptions& options) {
  return taylor_expand(system.data().f, system.data().states, point, options,
                       fmt::format("{} about its equilibrium", system.name()), "taylor_about",
                       "the expansion point");
}

}  // namespace lyapkit
