#include "symbolic/dynamics.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "lib/error.h"
#include "symbolic/dynamics_internal.h"
#include "symbolic/message_internal.h"
#include "symbolic/model/expression_text_internal.h"
#include "symbolic/model/real_constant_internal.h"
#include "symbolic/rational_internal.h"
#include "symbolic/taylor_system_internal.h"

namespace lyapkit {
namespace {

using internal::first_line;

constexpr double kMaxRationalTolerance = 1e-6;
constexpr double kEquilibriumTolerance = 1e-12;  // |F(0)| accepted as 0 for float formulas
constexpr double kSepTolerance = 1e-9;           // |P_m − P_e sin a| / max(1, P_e)

// Zero parts F_0..F_order of both components.
TaylorSystemData zero_parts(int order) {
  TaylorSystemData data;
  for (auto& component : data.parts)
    for (int k = 0; k <= order; ++k) component.emplace_back(k + 1, cln::cl_RA(0));
  return data;
}

// An exact rational for a coefficient expression: exact numbers as they are, anything else
// (floats, sin(1/2), Pi) evaluated and rationalised.
cln::cl_RA coefficient(const GiNaC::ex& c, double tolerance, const char* where,
                       const char* component) {
  if (GiNaC::is_a<GiNaC::numeric>(c) && GiNaC::ex_to<GiNaC::numeric>(c).is_rational())
    return cln::the<cln::cl_RA>(GiNaC::ex_to<GiNaC::numeric>(c).to_cl_N());
  const std::optional<double> value = internal::real_constant(c);
  if (!value)
    throw Error(fmt::format(
        "{}: {} has a Taylor coefficient that is not a real number of a double's range: {}", where,
        component, fmt::streamed(c)));
  return internal::rationalize(*value, tolerance);
}

// F(0) = 0: exactly for an exact number, to kEquilibriumTolerance for anything else.
bool vanishes(const GiNaC::ex& c) {
  if (GiNaC::is_a<GiNaC::numeric>(c) && GiNaC::ex_to<GiNaC::numeric>(c).is_rational())
    return c.is_zero();
  const std::optional<double> value = internal::real_constant(c);
  return value && std::abs(*value) <= kEquilibriumTolerance;
}

double evaluate(const GiNaC::ex& f, const ExprSystem& system, const Eigen::Vector2d& x) {
  GiNaC::ex value;
  try {
    value = f.subs(GiNaC::lst{system.x1 == x[0], system.x2 == x[1]}).evalf();
  } catch (const std::exception& e) {
    throw Error(fmt::format("rhs: cannot evaluate {} at ({}, {}): {}", fmt::streamed(f), x[0], x[1],
                            first_line(e.what())));
  }
  if (!GiNaC::is_a<GiNaC::numeric>(value) || !GiNaC::ex_to<GiNaC::numeric>(value).is_real())
    throw Error(fmt::format("rhs: {} is not real at ({}, {})", fmt::streamed(f), x[0], x[1]));
  return GiNaC::ex_to<GiNaC::numeric>(value).to_double();
}

}  // namespace

void check_taylor_options(const TaylorOptions& options, const char* where) {
  if (options.order < 1 || options.order > kMaxTaylorOrder)
    throw Error(fmt::format("{}: Taylor order must be 1..{}, got {}", where, kMaxTaylorOrder,
                            options.order));
  if (!(options.rational_tolerance >= 0.0 && options.rational_tolerance <= kMaxRationalTolerance))
    throw Error(fmt::format("{}: rational_tolerance must be in [0, {}], got {}", where,
                            kMaxRationalTolerance, options.rational_tolerance));
}

TaylorSystem taylor_expand(const ExprSystem& system, const TaylorOptions& options,
                           const char* where) {
  check_taylor_options(options, where);
  TaylorSystemData data = zero_parts(options.order);
  const GiNaC::symbol t("t");
  const std::array<const GiNaC::ex*, 2> f = {&system.f1, &system.f2};
  const std::array<const char*, 2> names = {"f1", "f2"};
  for (int n = 0; n < 2; ++n) {
    try {
      // Coefficient of t^k in F(t x) is the homogeneous part F_k(x).
      const GiNaC::ex scaled =
          f[n]->subs(GiNaC::lst{system.x1 == t * system.x1, system.x2 == t * system.x2});
      const GiNaC::ex poly =
          GiNaC::series_to_poly(scaled.series(t == 0, options.order + 1)).expand();
      if (poly.ldegree(t) < 0)
        throw Error(fmt::format("{}: {} is singular at the origin", where, names[n]));
      if (!vanishes(poly.coeff(t, 0)))
        throw Error(fmt::format("{}: the origin is not an equilibrium: {}(0, 0) = {}", where,
                                names[n], fmt::streamed(poly.coeff(t, 0))));
      for (int k = 1; k <= options.order; ++k) {
        const GiNaC::ex part = poly.coeff(t, k);
        for (int i = 0; i <= k; ++i)
          data.parts[n][k][i] = coefficient(part.coeff(system.x1, i).coeff(system.x2, k - i),
                                            options.rational_tolerance, where, names[n]);
      }
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw Error(fmt::format("{}: {} has no Taylor series about the origin: {}", where, names[n],
                              first_line(e.what())));
    }
  }
  data.rhs = [system](const Eigen::Vector2d& x) -> Eigen::Vector2d {
    return {evaluate(system.f1, system, x), evaluate(system.f2, system, x)};
  };
  data.description = system.description;
  return TaylorSystem(std::make_shared<const TaylorSystemData>(std::move(data)));
}

TaylorSystem taylor_from_strings(const std::string& f1, const std::string& f2,
                                 const TaylorOptions& options) {
  constexpr const char* kWhere = "taylor_from_strings";
  ExprSystem system;
  GiNaC::symtab symbols;
  symbols["x1"] = system.x1;
  symbols["x2"] = system.x2;
  GiNaC::parser reader(symbols, /*strict=*/true);
  const auto parse = [&](const std::string& text, const char* name) {
    const std::string problem = internal::expression_text_problem(text);
    if (!problem.empty())
      throw Error(fmt::format("{}: cannot parse {} = {}", kWhere, name, problem));
    try {
      return reader(text);
    } catch (const std::exception& e) {
      throw Error(fmt::format("{}: cannot parse {} = '{}' (formulas in x1, x2): {}", kWhere, name,
                              text, first_line(e.what())));
    }
  };
  system.f1 = parse(f1, "f1");
  system.f2 = parse(f2, "f2");
  system.description = fmt::format("dx1/dt = {}, dx2/dt = {}", f1, f2);
  return taylor_expand(system, options, kWhere);
}

void require_equilibrium(const StageModel& stage, double delta, const char* where) {
  const double mismatch = stage.Pm - stage.Pe * std::sin(delta - stage.theta1);
  if (!(std::abs(mismatch) <= kSepTolerance * std::max(1.0, stage.Pe)))
    throw Error(fmt::format(
        "{}: delta_s = {} rad is not an equilibrium (P_m - P_e sin(delta_s - theta1) = {:.3g})",
        where, delta, mismatch));
}

TaylorSystem taylor_gfl(const StageModel& stage, double sep_delta, const TaylorOptions& options) {
  constexpr const char* kWhere = "taylor_gfl";
  check_taylor_options(options, kWhere);
  require_equilibrium(stage, sep_delta, kWhere);
  const double a = sep_delta - stage.theta1;
  const auto rational = [&](double x) {
    return internal::rationalize(x, options.rational_tolerance);
  };
  const cln::cl_RA ps = rational(stage.Pe * std::sin(a)), pc = rational(stage.Pe * std::cos(a));
  const cln::cl_RA ds = rational(stage.D * std::sin(a)), dc = rational(stage.D * std::cos(a));
  // k-th derivatives at x1 = 0 of P_e sin(x1 + a) and D cos(x1 + a), by k mod 4.
  const std::array<cln::cl_RA, 4> pe_sin = {ps, pc, -ps, -pc};
  const std::array<cln::cl_RA, 4> d_cos = {dc, -ds, -dc, ds};

  TaylorSystemData data = zero_parts(options.order);
  data.parts[0][1][0] = 1;   // dx1/dt = x2
  cln::cl_RA factorial = 1;  // (k − 1)!
  for (int k = 1; k <= options.order; ++k) {
    // −P_e sin^(k)(a)/k! x1^k − D cos^(k−1)(a)/(k−1)! x1^(k−1) x2
    data.parts[1][k][k - 1] = -d_cos[(k - 1) % 4] / factorial;
    factorial = factorial * k;
    data.parts[1][k][k] = -pe_sin[k % 4] / factorial;
  }
  data.rhs = [stage, sep_delta](const Eigen::Vector2d& x) {
    return stage.rhs({x[0] + sep_delta, x[1]});
  };
  data.description = fmt::format(
      "GFL eq. (3) about delta_s = {:.17g} rad: Pm = {:.17g}, Pe = {:.17g}, D = {:.17g}, "
      "theta1 = {:.17g}",
      sep_delta, stage.Pm, stage.Pe, stage.D, stage.theta1);
  return TaylorSystem(std::make_shared<const TaylorSystemData>(std::move(data)));
}

}  // namespace lyapkit
