// A 2-state autonomous system as GiNaC expressions. Internal: includes GiNaC, so only
// symbolic/*.cpp may include it.
#pragma once

#include <ginac/ginac.h>

#include <string>

#include "symbolic/dynamics.h"

namespace lyapkit {

// dx1/dt = f1, dx2/dt = f2, expressions in the symbols x1, x2 with the origin an equilibrium.
struct ExprSystem {
  GiNaC::symbol x1{"x1"}, x2{"x2"};
  GiNaC::ex f1, f2;
  std::string description;
};

// Throws Error (message prefixed by `where`) unless options.order is 1..kMaxTaylorOrder and
// options.rational_tolerance is in [0, 1e-6].
void check_taylor_options(const TaylorOptions& options, const char* where);

// The Taylor parts of `system` up to options.order, by series in t of F(t·x) about t = 0.
// Throws Error as taylor_from_strings does; `where` names the caller in messages.
TaylorSystem taylor_expand(const ExprSystem& system, const TaylorOptions& options,
                           const char* where);

}  // namespace lyapkit
