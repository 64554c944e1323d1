// The exact side of TaylorSystem and the series expansion behind its factories. Internal:
// includes GiNaC and CLN, so only symbolic/*.cpp may include it.
#pragma once

#include <cln/rational.h>
#include <ginac/ginac.h>

#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "symbolic/taylor_system.h"

namespace lyapkit {

struct TaylorSystemData {
  // All parts zero: n states, F_0..F_degree.
  TaylorSystemData(int n, int degree);

  std::shared_ptr<const MonomialOrder> order;  // n states, max degree = Taylor order
  // parts[i][k][m] = coefficient of monomial (k, m) in F_k of component i; k = 0 is 0.
  std::vector<std::vector<std::vector<cln::cl_RA>>> parts;
  std::string description;
};

// Coefficient m (graded order) of F_k of component i in arithmetic S: exactly, or the double
// rounded from it.
template <class S>
S taylor_coefficient(const TaylorSystem& system, int i, int k, int m) {
  if constexpr (std::is_same_v<S, cln::cl_RA>) {
    return system.data().parts[i][k][m];
  } else {
    return system.truncated(i).part(k)[m];
  }
}

// Throws Error (message prefixed by `where`) unless options.order is 1..kMaxTaylorOrder and
// options.rational_tolerance is in [0, 1e-6].
void check_taylor_options(const TaylorOptions& options, const char* where);

// The Taylor parts of f (expressions in x) about x = point, up to options.order: the
// coefficient of t^k in f(point + t·x) is F_k(x). `where` names the caller and `point_name` the
// point (e.g. "the origin") in messages.
TaylorSystem taylor_expand(const std::vector<GiNaC::ex>& f, const std::vector<GiNaC::symbol>& x,
                           const Eigen::VectorXd& point, const TaylorOptions& options,
                           std::string description, const char* where, const char* point_name);

}  // namespace lyapkit
