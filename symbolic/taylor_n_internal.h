// The exact side of TaylorSystemN and the series expansion behind its factories. Internal:
// includes GiNaC and CLN, so only symbolic/*.cpp may include it.
#pragma once

#include <cln/rational.h>
#include <ginac/ginac.h>

#include <memory>
#include <string>
#include <vector>

#include "symbolic/taylor_n.h"

namespace lyapkit {

struct TaylorSystemNData {
  std::shared_ptr<const MonomialOrder> order;  // n states, max degree = Taylor order
  // parts[i][k][m] = coefficient of monomial (k, m) in F_k of component i; k = 0 is 0.
  std::vector<std::vector<std::vector<cln::cl_RA>>> parts;
  std::string description;
};

// The Taylor parts of f (expressions in x) about x = point, up to options.order: the
// coefficient of t^k in f(point + t·x) is F_k(x). `where` names the caller in messages.
TaylorSystemN taylor_expand_n(const std::vector<GiNaC::ex>& f, const std::vector<GiNaC::symbol>& x,
                              const Eigen::VectorXd& point, const TaylorOptions& options,
                              std::string description, const char* where);

}  // namespace lyapkit
