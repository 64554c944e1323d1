// The expressions behind an ExpressionSystem. Internal: includes GiNaC, so only symbolic/*.cpp
// may include it.
#pragma once

#include <ginac/ginac.h>

#include <vector>

#include "symbolic/model/expression_system.h"

namespace lyapkit {

struct ExpressionSystemData {
  std::vector<GiNaC::symbol> states;
  std::vector<GiNaC::ex> f;      // dx_i/dt in the states, parameters already numbers
  ExpressionTape rhs, jacobian;  // jacobian: ∂f_i/∂x_j at output i·n + j
};

// Compiles f (one expression per state, in `states` only) into an ExpressionSystem. Throws
// Error, prefixed by `where`, as compile_tape does.
std::shared_ptr<const ExpressionSystem> make_expression_system(
    std::string name, std::vector<StateInfo> info, std::vector<NamedValue> parameters,
    std::vector<NamedValue> derived, std::vector<GiNaC::symbol> states, std::vector<GiNaC::ex> f,
    const std::string& where);

}  // namespace lyapkit
