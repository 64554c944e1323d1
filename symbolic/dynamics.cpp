#include "symbolic/dynamics.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "lib/error.h"
#include "lib/gfl/gfl_system.h"
#include "symbolic/model/expression_system.h"
#include "symbolic/rational_internal.h"
#include "symbolic/taylor_system_internal.h"

namespace lyapkit {
namespace {

constexpr double kSepTolerance = 1e-9;  // |P_m − P_e sin a| / max(1, P_e)

}  // namespace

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

  // Graded order of 2 states: monomial m of degree k is x1^(k−m) x2^m.
  auto data = std::make_shared<TaylorSystemData>(2, options.order);
  data->parts[0][1][1] = 1;  // dx1/dt = x2
  cln::cl_RA factorial = 1;  // (k − 1)!
  for (int k = 1; k <= options.order; ++k) {
    // −P_e sin^(k)(a)/k! x1^k − D cos^(k−1)(a)/(k−1)! x1^(k−1) x2
    data->parts[1][k][1] = -d_cos[(k - 1) % 4] / factorial;
    factorial = factorial * k;
    data->parts[1][k][0] = -pe_sin[k % 4] / factorial;
  }
  data->description = fmt::format(
      "GFL eq. (3) about delta_s = {:.17g} rad: Pm = {:.17g}, Pe = {:.17g}, D = {:.17g}, "
      "theta1 = {:.17g}",
      sep_delta, stage.Pm, stage.Pe, stage.D, stage.theta1);
  return TaylorSystem(std::move(data));
}

TaylorSystem taylor_of(const FaultScenario& scenario, const TaylorOptions& order,
                       const char* where) {
  const System& post = scenario.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = scenario.post_fault_equilibrium();
  if (const auto* gfl = dynamic_cast<const GflSystem*>(&post))
    return taylor_gfl(gfl->stage(), sep[0], order);
  if (const auto* file = dynamic_cast<const ExpressionSystem*>(&post))
    return taylor_about(*file, sep, order);
  throw Error(fmt::format(
      "{}: system {} offers no Taylor data of its dynamics (the built-in GFL model's or a "
      "model file's)",
      where, post.name()));
}

}  // namespace lyapkit
