// The double value of a constant GiNaC expression, checked. Internal: includes GiNaC, so only
// symbolic/*.cpp may include it.
#pragma once

#include <ginac/ginac.h>

#include <optional>

namespace lyapkit::internal {

// The value of `e` (no symbols) when it and every subexpression of it evaluate to a real number
// of magnitude at most DBL_MAX (below DBL_MIN it is 0, as in a double) and no exp, sinh, cosh or
// tanh has an argument beyond 709 in magnitude; empty otherwise. GiNaC's evalf beyond CLN's
// float range is silently wrong (exp(exp(exp(10))) evaluates to 1), so each subexpression is
// checked before any larger one is evaluated from it. A function of a float (cosh(1e300)) is
// evaluated by GiNaC when the expression is built, before any check can see it.
std::optional<double> real_constant(const GiNaC::ex& e);

}  // namespace lyapkit::internal
